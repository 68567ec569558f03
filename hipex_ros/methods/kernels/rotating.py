"""
Compiled face sums of a rotating body: local velocity, local Mach, Cp and loads in one pass.

The numpy path (integration/rates.py `rate_sums`) is the definition; per condition and face i
this kernel computes the same quantities (docs/interfaces.md section 1; the local-velocity rule
of rates.py, Etkin and Reid, "Dynamics of Flight", 3rd ed., sec. 4.2):

    n . v = V d . n + omega . (r x n),  |v|^2 = V^2 + 2 V (d x omega) . r + |omega|^2 |r|^2
    - (omega . r)^2,  sin theta = n . v / |v|,  M_i = |v| / a,

then the law's Cp at (theta_i, M_i) scaled by |v|^2 / V^2, on the lit faces (sin theta > 0;
Cp = 0 in shadow), and the outputs of rates.rate_sums: the 6 load sums, the largest Cp and
its face, the largest sin theta and its face, the detached count and area.  Laws (`LAWS`):

- newtonian: Cp = 2 sin^2 theta (Anderson, Hypersonic and HTGD, eq. 3.1);
- modified-newtonian: Cp,max(M_i) sin^2 theta (Lees; Anderson, eq. 3.15), Cp,max the
  Rayleigh pitot value at the LOCAL Mach number (normal_shock.rayleigh_pitot_cp_max, NACA
  1135 eq. 100; for gamma = 1.4 the powers 3.5 and 2.5 are x^3 y^2 sqrt(x y));
- tangent-wedge: the weak attached shock at the local Mach number (kernels/tangent_wedge.py
  `_attached_cp`, its per-condition constants computed per face), sin(theta_max) from the
  wave angle beta* of NACA 1135 eq. 168 by sqrt only (sin(atan2(y, x)) = y / hypot(x, y));
  beyond detachment Cp,max sin^2 theta.

A face is detached where s > sin(theta_max) at its local Mach number, the rule of the
pressure driver (kernels/driver.py): the detached count may differ from numpy's only for a
face within about 1e-14 of that threshold.  A condition with a face at a local Mach number
below 1 or not finite is flagged and the caller runs the numpy path on it, which checks or
refuses it (bad input, not a threshold).  Otherwise the two paths agree to rounding
(test/test_fused_rates.py).
"""

import math
from typing import Callable, NamedTuple

import numpy as np

from hipex_ros.methods.kernels import njit
from hipex_ros.methods.kernels.first_max import first_max
from hipex_ros.methods.kernels.tangent_wedge import _attached_cp

#: Law codes of the kernel (registry.Method.rotating names one).
LAWS = {"newtonian": 0, "modified-newtonian": 1, "tangent-wedge": 2}
_TINY = 1.0e-30  # floor of M^2 - 1, as gasdynamics.oblique_shock
_ROOT_HALF = math.sqrt(0.5)
_THIRD = 1.0 / 3.0
#: Per-condition constants of the kernel (`_condition`).
N_CONDITION = 13
#: Rows of the per-face array (`face_array`): n (3), r x n (3), r = c - r_ref (3), |r|^2.
N_FACE = 10
#: Columns of the float and int outputs of `rate_rows`.
N_FLOAT, N_INT = 9, 4


def face_array(normals: np.ndarray, centroids: np.ndarray, moment_ref_m) -> np.ndarray:
    """
    Per-face inputs of the kernel, (N_FACE, F) float: n, r x n, r = c - r_ref, |r|^2.

    Parameters
    ----------
    normals, centroids : (F, 3) float
        Unit outward normals and centroids, body axes, m.
    moment_ref_m : (3,) float
        The point the rates are about, m.

    """
    r = centroids - np.asarray(moment_ref_m, dtype=float)
    return np.ascontiguousarray(np.concatenate(
        [normals.T, np.cross(r, normals).T, r.T, np.einsum("ij,ij->i", r, r)[None]]))


@njit(inline="always", error_model="numpy")
def _pitot_cp(m, g, gp1, gm1, ex1, ex2, rational):
    """
    Rayleigh pitot Cp,max at Mach m (normal_shock.rayleigh_pitot_cp_max, NACA 1135 eq. 100).

    2 (x^(g/(g-1)) y^(1/(g-1)) - 1) / (g M^2), x = (g+1) M^2 / 2, y = (g+1) / (2 g M^2 - g + 1);
    for gamma = 1.4 (`rational`) x^3.5 y^2.5 = x^3 (g+1)^3 M sqrt(1/2) / (D^2 sqrt(D)),
    D = 2 g M^2 - g + 1: one division and one square root.
    """
    m2 = m * m
    x = 0.5 * gp1 * m2
    if rational:
        d = 2.0 * g * m2 - gm1
        q = d * d * math.sqrt(d)
        top = x * x * x * (gp1 * gp1 * gp1) * m * _ROOT_HALF
        return 2.0 * (top - q) / (q * g * m2)
    return 2.0 * (x ** ex1 * (gp1 / (2.0 * g * m2 - gm1)) ** ex2 - 1.0) / (g * m2)


@njit(inline="always", error_model="numpy")
def _wedge_cp(s, m, g, gp1, gm1, ex1, ex2, rational):
    """
    Tangent-wedge Cp at sin theta = s > 0 and Mach m, and 1 where detached (else 0).

    The constants of kernels/tangent_wedge.py `_constants` for this face's Mach number with
    shared divisions, and sin^2(theta_max) = y^2 / (x^2 + y^2) of its atan2(y, x), y^2 and
    x^2 from sin^2 beta* without a root; no branch (vectorized).  A detached face's attached
    value (finite: -z and S^2 - 4 P are clipped) is computed and discarded.
    """
    m2 = m * m
    m2m1 = m2 - 1.0
    mm = max(m2m1, _TINY)
    a = 1.0 + 0.5 * gm1 * m2
    b = 1.0 + 0.5 * gp1 * m2
    inv_bmm = 1.0 / (b * mm)
    e = 3.0 * a * inv_bmm
    scale = b * b * math.sqrt(mm) * inv_bmm * _THIRD   # b / (3 sqrt(M^2 - 1))
    inv_gm2 = 1.0 / (g * m2)
    k = 2.0 * g / gp1
    root = math.sqrt(gp1 * (gp1 / 16.0 * m2 * m2 + 0.5 * gm1 * m2 + 1.0))
    sin2 = min((0.25 * gp1 * m2 - 1.0 + root) * inv_gm2, 1.0)
    y = m2 * sin2 - 1.0
    y2 = 4.0 * (1.0 - sin2) * (y * y)
    x = m2 * (g + 1.0 - 2.0 * sin2) + 2.0
    hyp2 = (s * s) * (sin2 * (x * x) + y2)   # s^2 / sin^2(theta_max), times y^2
    attached = _attached_cp(s, scale, 0.5 * (1.0 + e), e, m2m1, 4.0 * k * m2, 1.0 - k,
                            2.0 * inv_gm2)
    beyond = hyp2 > y2   # the driver's rule, s > sin(theta_max) (kernels/driver.py)
    detached = _pitot_cp(m, g, gp1, gm1, ex1, ex2, rational) * (s * s)
    return (detached if beyond else attached), (1 if beyond else 0)


@njit(error_model="numpy")
def _condition(direction, speed, omega, sound, k):
    """
    Write the per-condition constants k (N_CONDITION,) of one condition.

    V d (3), omega (3), V^2, 2 V (d x omega) (3), |omega|^2, 1 / a, 1 / V^2 of direction (3,),
    speed, omega (3,) and sound.
    """
    dx, dy, dz = direction[0], direction[1], direction[2]
    ox, oy, oz = omega[0], omega[1], omega[2]
    k[0], k[1], k[2] = dx * speed, dy * speed, dz * speed
    k[3], k[4], k[5] = ox, oy, oz
    k[6] = speed * speed
    twice = 2.0 * speed
    k[7] = (dy * oz - dz * oy) * twice
    k[8] = (dz * ox - dx * oz) * twice
    k[9] = (dx * oy - dy * ox) * twice
    k[10] = ox * ox + oy * oy + oz * oz
    k[11] = 1.0 / sound
    k[12] = 1.0 / (speed * speed)


@njit(inline="always", error_model="numpy")
def _flow_loop(cond, faces, s_all, v2_all, cp_all, law, g, loads_t, sums):
    """
    Body of `_local_flow`, inlined with `law` a constant: 0 and 1 also write Cp on q_inf.

    law 0: Newton, 2 sin^2 theta |v|^2 / V^2; 1: modified Newtonian for gamma = 1.4 (the
    local |v| serves sin theta and the Mach number); 2: no Cp.  Laws 0 and 1 also sum the
    loads: sums[0:6] = sum of Cp loads_t (6, F) (in the same pass: each point read once).
    """
    bad = slow = 0
    t0 = t1 = t2 = t3 = t4 = t5 = 0.0
    inv_a, inv_v2 = cond[11], cond[12]
    inv_a2 = inv_a * inv_a
    gp1, gm1 = g + 1.0, g - 1.0
    vx, vy, vz, ox, oy, oz = cond[0], cond[1], cond[2], cond[3], cond[4], cond[5]
    v2, tx, ty, tz, o2 = cond[6], cond[7], cond[8], cond[9], cond[10]
    nx, ny, nz, wx, wy, wz = faces[0], faces[1], faces[2], faces[3], faces[4], faces[5]
    rx, ry, rz, r2 = faces[6], faces[7], faces[8], faces[9]
    for f in range(s_all.shape[0]):
        normal = (vx * nx[f] + vy * ny[f] + vz * nz[f]) + (ox * wx[f] + oy * wy[f] + oz * wz[f])
        along = ox * rx[f] + oy * ry[f] + oz * rz[f]
        speed2 = (v2 + (tx * rx[f] + ty * ry[f] + tz * rz[f])) + o2 * r2[f] - along * along
        v2_all[f] = speed2
        speed = math.sqrt(speed2)
        sin = normal / speed
        s_all[f] = sin
        bad += not abs(sin) <= 1.5
        slow += not speed2 * inv_a2 >= 1.0
        if law != 2:
            if law == 0:
                cp = 2.0 * sin * sin * (speed2 * inv_v2)
            else:
                cp = (_pitot_cp(speed * inv_a, g, gp1, gm1, 0.0, 0.0, True) * (sin * sin)
                      * (speed2 * inv_v2))
            cp = cp if sin > 0.0 else 0.0
            cp_all[f] = cp
            t0 += cp * loads_t[0, f]
            t1 += cp * loads_t[1, f]
            t2 += cp * loads_t[2, f]
            t3 += cp * loads_t[3, f]
            t4 += cp * loads_t[4, f]
            t5 += cp * loads_t[5, f]
    sums[0], sums[1], sums[2], sums[3], sums[4], sums[5] = t0, t1, t2, t3, t4, t5
    return bad, slow


@njit(error_model="numpy", fastmath={"reassoc", "nsz"})
def _local_flow(cond, faces, s_all, v2_all, cp_all, law, g, loads_t, sums):
    """
    Write sin theta (F,) and |v|^2 (F,) of every face for one condition (vectorized loop).

    With law 0 (Newton), or 1 (modified Newtonian) and gamma = 1.4, also Cp on q_inf (F,)
    and its six load sums into sums (reassociated, as `_load_sums`).  Returns the number of
    faces with sin theta NaN or above 1.5 (|v| -> 0), and the number with a local Mach
    number below 1 (or NaN).
    """
    if law == 0:
        return _flow_loop(cond, faces, s_all, v2_all, cp_all, 0, g, loads_t, sums)
    if law == 1 and g == 1.4:
        return _flow_loop(cond, faces, s_all, v2_all, cp_all, 1, g, loads_t, sums)
    return _flow_loop(cond, faces, s_all, v2_all, cp_all, 2, g, loads_t, sums)


@njit(error_model="numpy")
def _modified_cp(s_all, v2_all, inv_v2, inv_a, g, cp_all):
    """Modified Newtonian Cp on q_inf at the local Mach number, 0 in shadow (any gamma)."""
    gp1, gm1 = g + 1.0, g - 1.0
    ex1, ex2 = g / gm1, 1.0 / gm1
    for f in range(s_all.shape[0]):
        s, speed2 = s_all[f], v2_all[f]
        if s > 0.0:
            m = math.sqrt(speed2) * inv_a
            cp_all[f] = (_pitot_cp(m, g, gp1, gm1, ex1, ex2, False) * (s * s)
                         * (speed2 * inv_v2))
        else:
            cp_all[f] = 0.0


@njit(inline="always", error_model="numpy")
def _wedge_loop(lit_s, lit_v2, inv_a, inv_v2, g, rational, lit_cp, lit_state):
    """Body of `_wedge_lit`, inlined with `rational` a constant (so that the loop vectorizes)."""
    gp1, gm1 = g + 1.0, g - 1.0
    ex1, ex2 = g / gm1, 1.0 / gm1
    hits = 0
    for j in range(lit_s.shape[0]):
        speed2 = lit_v2[j]
        cp, state = _wedge_cp(lit_s[j], math.sqrt(speed2) * inv_a, g, gp1, gm1, ex1, ex2,
                              rational)
        lit_cp[j] = cp * (speed2 * inv_v2)
        lit_state[j] = state
        hits += state > 0
    return hits


@njit(error_model="numpy")
def _wedge_lit(lit_s, lit_v2, inv_a, inv_v2, g, rational, lit_cp, lit_state):
    """
    Tangent-wedge Cp on q_inf of the lit faces lit_s, lit_v2 (n,) into lit_cp, lit_state (n,).

    Returns the number of detached faces.
    """
    if rational:
        return _wedge_loop(lit_s, lit_v2, inv_a, inv_v2, g, True, lit_cp, lit_state)
    return _wedge_loop(lit_s, lit_v2, inv_a, inv_v2, g, False, lit_cp, lit_state)


@njit(error_model="numpy", fastmath={"reassoc", "nsz"})
def _load_sums(cp_all, loads_t, out):
    """out[0:6] = sum over faces of cp_all (F,) loads_t (6, F) (reassociated: vectorized)."""
    for k in range(6):
        row = loads_t[k]
        total = 0.0
        for f in range(cp_all.shape[0]):
            total += cp_all[f] * row[f]
        out[k] = total


@njit(error_model="numpy")
def _face_average(values, weights, out):
    """Write into out (F / P,) the weighted sums of each P consecutive values (F,); return it."""
    per_face = weights.shape[0]
    if per_face == 1:
        out[:] = values
        return out
    for i in range(out.shape[0]):
        total = 0.0
        for k in range(per_face):
            total += weights[k] * values[i * per_face + k]
        out[i] = total
    return out


@njit(error_model="numpy")
def rate_rows(law, direction, speed, omega, sound, faces, areas, loads_t, g, weights, fout,
              iout):
    """
    The outputs of rates.rate_sums for c conditions, all faces.

    direction (c, 3), speed (c,) m/s, omega (c, 3) rad/s, sound (c,) m/s: the conditions;
    law: a LAWS code; faces (N_FACE, F) (`face_array`) of F points, P consecutive points per
    face with the weights (P,) (sum 1) of their face averages (integration/within_face.py;
    [1.0]: the faces themselves); areas (F,) the points' shares; loads_t (6, F) the transposed
    [n A, r x n A]; g: gamma.  Out: fout (c, N_FLOAT) = sums (6), the largest face average of
    Cp and of sin theta, detached area; iout (c, N_INT) = their faces, the count of faces
    with a detached point, flag (1 where the numpy path must decide the row).
    """
    n_face = faces.shape[1]
    per_face = weights.shape[0]
    rational = g == 1.4
    average = np.empty(n_face // per_face)
    s_all, v2_all, cp_all = np.empty(n_face), np.empty(n_face), np.empty(n_face)
    lit_s, lit_v2, lit_cp = np.empty(n_face), np.empty(n_face), np.empty(n_face)
    lit_face = np.empty(n_face, dtype=np.int64)
    lit_state = np.empty(n_face, dtype=np.int64)
    k = np.empty(N_CONDITION)
    for c in range(speed.shape[0]):
        _condition(direction[c], speed[c], omega[c], sound[c], k)
        inv_a, inv_v2 = k[11], k[12]
        row = fout[c]
        bad, slow = _local_flow(k, faces, s_all, v2_all, cp_all, law, g, loads_t, row)
        iout[c, 3] = bad > 0 or (law != 0 and slow > 0)
        if iout[c, 3]:
            continue
        fout[c, 7], iout[c, 1] = first_max(_face_average(s_all, weights, average))
        top_face = iout[c, 1]
        n_lit = 0
        if law == 2:
            for f in range(n_face):  # gather the lit faces (store always, advance if lit)
                s = s_all[f]
                lit_s[n_lit], lit_v2[n_lit], lit_face[n_lit] = s, v2_all[f], f
                n_lit += s > 0.0
        hits = 0
        if law == 1 and not rational:  # (laws 0 and 1 at gamma = 1.4: Cp and sums from
            _modified_cp(s_all, v2_all, inv_v2, inv_a, g, cp_all)          # _local_flow)
            _load_sums(cp_all, loads_t, row)
        elif law == 2:
            hits = _wedge_lit(lit_s[:n_lit], lit_v2[:n_lit], inv_a, inv_v2, g, rational,
                              lit_cp, lit_state)
            cp_all[:] = 0.0
            detached_area = 0.0
            hits = 0
            last = -1
            for j in range(n_lit):
                cp_all[lit_face[j]] = lit_cp[j]
                if lit_state[j] > 0:
                    detached_area += areas[lit_face[j]]
                    face = lit_face[j] // per_face   # (points in order: a face's together)
                    hits += face != last
                    last = face
            fout[c, 8] = detached_area
            _load_sums(cp_all, loads_t, row)
        if law != 2:
            fout[c, 8] = 0.0
        iout[c, 2] = hits
        best, best_face = first_max(_face_average(cp_all, weights, average))
        if not best > 0.0:  # no face lit: 0, at the steepest face
            best, best_face = 0.0, top_face
        fout[c, 6], iout[c, 0] = best, best_face


class RotatingKernel(NamedTuple):
    """
    The compiled rotating-body sums: `rate_rows`, `face_array`, LAWS and `warm`.

    warm() compiles the kernel or loads it from numba's disk cache.
    """

    rows: Callable
    faces: Callable
    laws: dict
    warm: Callable


def warm() -> None:
    """Compile, or load from the disk cache, the kernel (two faces, every law, two gammas)."""
    normals = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    faces = face_array(normals, 0.5 * normals, np.zeros(3))
    for code in LAWS.values():
        for gamma in (1.4, 1.3):
            rate_rows(code, np.array([[1.0, 0.0, 0.0]]), np.array([2000.0]),
                      np.array([[0.0, 0.1, 0.0]]), np.array([300.0]), faces, np.ones(2),
                      np.ones((6, 2)), gamma, np.ones(1), np.empty((1, N_FLOAT)),
                      np.empty((1, N_INT), dtype=np.int64))


#: The compiled rotating-body kernel (methods.kernels).
FUSED = RotatingKernel(rate_rows, face_array, LAWS, warm)
