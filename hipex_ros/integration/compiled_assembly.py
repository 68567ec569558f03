"""
Compiled assembly of a result: the face sums and the freestream into every column at once.

The same algebra, step for step, as the numpy assembly of integration.forces.evaluate (its
reference, test/test_live_path.py): body coefficients C = -sums / S (forces, and moments
over S L), wind-axis coefficients by T_WB (Zipfel eq. 3.17, frames.wind_to_body), q = rho V^2
/ 2, Re = rho V L / mu, the flow temperature behind the shock of the steepest face (the
compiled ratio of kernels/temperature.py, NACA Report 1135 eqs. 95, 150) and the stagnation
temperature T (1 + (gamma - 1)/2 M^2) (NACA 1135 eq. 43), the faces of max Cp and of max
flow temperature (extremes.face_columns), the loads q S C; written as one scalar loop over
the conditions: one call costs a few microseconds for the live case's one condition, where
the numpy assembly's fifty small array calls cost about 40 us. `directions` is the airspeed
direction, T_BW's first column. A calorically perfect gas only (integration.evaluate takes
the numpy assembly for equilibrium air). Imported only where a compiled evaluation is asked
for (numba is imported with it).
"""

import math
from operator import itemgetter

import numpy as np

from hipex_ros.integration.result import AeroResult, POINT_KEYS
from hipex_ros.methods.kernels import njit
from hipex_ros.methods.kernels.temperature import _ratios

#: The integer columns of a result (the rows of the int table), in POINT_KEYS order.
INT_KEYS = ("detached_faces", "max_cp_face_index", "max_temperature_face_index",
            "floored_faces", "shielded_faces")
#: The float columns (the rows of the float table), in POINT_KEYS order.
FLOAT_KEYS = tuple(k for k in POINT_KEYS if k not in INT_KEYS and k != "method")
_F = {key: row for row, key in enumerate(FLOAT_KEYS)}
_N_FLOAT = len(FLOAT_KEYS) + 6          # then force_n (3 rows) and moment_nm (3 rows)
#: The rows of [float table rows, int table rows, method] in POINT_KEYS order.
_ORDER = itemgetter(*[_F[k] if k in _F else
                      (_N_FLOAT + INT_KEYS.index(k) if k in INT_KEYS else _N_FLOAT + 5)
                      for k in POINT_KEYS])
(_ALT, _VEL, _MACH, _Q, _RE, _ALPHA, _BETA, _T, _P, _RHO, _CX, _CY, _CZ, _CD, _CYW, _CL,
 _CLR, _CM, _CN, _MAXCP, _TMAX, _T0, _DAF, _CPX, _CPY, _CPZ, _CPA, _TX, _TY, _TZ, _TA,
 _SAF) = range(len(FLOAT_KEYS))


@njit(error_model="numpy")
def directions(alpha, beta, out):
    """The airspeed direction (C, 3) into out: T_BW's first column (cos a cos b, sin b, ...)."""
    for i in range(alpha.shape[0]):
        cb = math.cos(beta[i])
        out[i, 0] = math.cos(alpha[i]) * cb
        out[i, 1] = math.sin(beta[i])
        out[i, 2] = math.sin(alpha[i]) * cb


@njit(error_model="numpy")
def _assemble(sums, max_cp, max_sin, detached, detached_area, cp_face, sin_face, floored,
              freestream, faces, constants, out, counts):
    """
    Fill out (_N_FLOAT, C) and counts (5, C); return the number of non-finite values.

    freestream (>= 9, C): FlightConditions.rows(), whose first nine are altitude, airspeed,
    Mach, alpha, beta, T, p, rho, mu (freestream.conditions.TABLE_FIELDS);
    constants: S m^2, L m, the mesh's area m^2, gamma; faces (F, 4): centroid m, area m^2.
    """
    altitude, velocity, mach, alpha, beta = (freestream[0], freestream[1], freestream[2],
                                             freestream[3], freestream[4])
    temperature, pressure, density, mu = freestream[5], freestream[6], freestream[7], freestream[8]
    area, length, total, g = constants[0], constants[1], constants[2], constants[3]
    moment_scale = area * length
    n = sums.shape[0]
    for i in range(n):                         # max sin(theta) -> theta, clipped to [-1, 1]
        out[_TMAX, i] = math.asin(min(max(max_sin[i], -1.0), 1.0))
    _ratios(mach, out[_TMAX], g, out[_TMAX])   # T2/T1 in place of theta
    bad = 0
    for i in range(n):
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        cb, sb = math.cos(beta[i]), math.sin(beta[i])
        cx, cy, cz = -sums[i, 0] / area, -sums[i, 1] / area, -sums[i, 2] / area
        # wind = body^T T_BW: the columns of T_BW (Zipfel eq. 3.17) dotted with body
        wx = cx * (ca * cb) + cy * sb + cz * (sa * cb)
        wy = cx * (-ca * sb) + cy * cb + cz * (-sa * sb)
        wz = cx * (-sa) + cy * 0.0 + cz * ca
        q = 0.5 * density[i] * velocity[i] ** 2
        t = temperature[i]
        m = mach[i]
        values = out[:, i]
        values[_ALT], values[_VEL], values[_MACH], values[_Q] = altitude[i], velocity[i], m, q
        values[_RE] = density[i] * velocity[i] * length / mu[i]
        values[_ALPHA], values[_BETA] = math.degrees(alpha[i]), math.degrees(beta[i])
        values[_T], values[_P], values[_RHO] = t, pressure[i], density[i]
        values[_CX], values[_CY], values[_CZ] = cx, cy, cz
        values[_CD], values[_CYW], values[_CL] = -wx, wy, -wz
        for k in range(3):
            values[_CLR + k] = -sums[i, 3 + k] / moment_scale
        values[_MAXCP] = max_cp[i]
        values[_TMAX] = t * values[_TMAX]
        values[_T0] = t * (1.0 + 0.5 * (g - 1.0) * m * m)
        values[_DAF] = detached_area[i] / total
        for k in range(4):
            values[_CPX + k] = faces[cp_face[i], k]
            values[_TX + k] = faces[sin_face[i], k]
        values[_SAF] = 0.0
        scale = q * area
        for k in range(3):
            values[_SAF + 1 + k] = values[_CX + k] * scale
            values[_SAF + 4 + k] = values[_CLR + k] * scale * length
        for k in range(values.shape[0]):
            if not math.isfinite(values[k]):
                bad += 1
        counts[0, i] = detached[i]
        counts[1, i] = cp_face[i]
        counts[2, i] = sin_face[i]
        counts[3, i] = floored[i]
        counts[4, i] = 0
    return bad


@njit(error_model="numpy")
def _friction_rows(base, force, moment, alpha, beta, q, constants, out):
    """
    Fill out (18, C): the coefficients with friction (9 rows), then the friction's own (9).

    base: the result's 9 coefficient rows (C,) CX CY CZ CD CYw CL Cl Cm Cn; force, moment
    (C, 3) the friction's, N and N m, body axes; q (C,) Pa; constants as `_assemble`'s.  The
    algebra of integration/viscous_loads.py `_add_friction` (the numpy reference): body = F /
    (q S), wind = body^T T_BW (Zipfel eq. 3.17), moment = M / (q S L).
    """
    area, length = constants[0], constants[1]
    for i in range(q.shape[0]):
        ca, sa = math.cos(alpha[i]), math.sin(alpha[i])
        cb, sb = math.cos(beta[i]), math.sin(beta[i])
        scale = q[i] * area
        cx, cy, cz = force[i, 0] / scale, force[i, 1] / scale, force[i, 2] / scale
        moment_scale = scale * length
        parts = (cx, cy, cz,
                 -(cx * (ca * cb) + cy * sb + cz * (sa * cb)),      # CD = -X_w
                 cx * (-ca * sb) + cy * cb + cz * (-sa * sb),       # CYw
                 -(cx * (-sa) + cz * ca),                           # CL = -Z_w
                 moment[i, 0] / moment_scale, moment[i, 1] / moment_scale,
                 moment[i, 2] / moment_scale)
        for k in range(9):
            out[9 + k, i] = parts[k]
            out[k, i] = base[k][i] + parts[k]


def friction_rows(result, force_n, moment_nm, conditions, reference, keys) -> np.ndarray:
    """
    (18, C): `result`'s 9 coefficients `keys` with the friction added, then the friction's.

    keys: CX CY CZ CD CYw CL Cl Cm Cn (that order); force_n, moment_nm (C, 3) the friction's
    loads, body axes (`_friction_rows`).
    """
    constants = np.array((reference.area_m2, reference.length_m))
    out = np.empty((18, force_n.shape[0]))
    _friction_rows(tuple(result[key] for key in keys), force_n, moment_nm,
                   conditions.alpha_rad, conditions.beta_rad, result["dynamic_pressure_pa"],
                   constants, out)
    return out


def assemble(mesh, conditions, parts, reference, gamma: float, name: str) -> AeroResult:
    """
    The AeroResult of C conditions from their face sums (extremes.FaceSums), compiled.

    Parameters
    ----------
    mesh : geometry.Mesh
        The mesh of the sums (its face table: centroids and areas).
    conditions : FlightConditions
        The C conditions.
    parts : extremes.FaceSums
        Their face sums.
    reference : integration.Reference
        S, L of the coefficients.
    gamma : float
        Ratio of specific heats (perfect gas).
    name : str
        The method's name (the "method" column).

    Returns
    -------
    AeroResult
        Every POINT_KEYS column (C,), force_n and moment_nm (C, 3); marked all finite when
        every number is (AeroResult.finite needs no pass then).

    """
    faces = mesh.cached("face-table", lambda: np.concatenate(
        (mesh.centroids, mesh.areas[:, None]), axis=1))
    constants = mesh.cached(("assembly", reference.area_m2, reference.length_m, gamma),
                            lambda: np.array((reference.area_m2, reference.length_m, mesh.area,
                                              gamma)))
    n = len(conditions)
    out = np.empty((_N_FLOAT, n))
    counts = np.empty((5, n), dtype=np.int64)
    bad = _assemble(*parts, conditions.rows(), faces, constants, out, counts)
    rows = list(out)
    rows.extend(counts)
    rows.append(name)
    return AeroResult(dict(zip(POINT_KEYS, _ORDER(rows))), out[_N_FLOAT - 6:_N_FLOAT - 3].T,
                      out[_N_FLOAT - 3:].T, all_finite=not bad)


def airspeed_directions(alpha_rad: np.ndarray, beta_rad: np.ndarray) -> np.ndarray:
    """(C, 3) airspeed directions in body axes of (C,) alpha, beta rad (compiled)."""
    out = np.empty((alpha_rad.shape[0], 3))
    directions(alpha_rad, beta_rad, out)
    return out
