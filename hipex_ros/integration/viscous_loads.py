"""
The viscous part of a result: friction coefficients and heating added to `evaluate`'s.

With `ViscousSettings` (hipex_ros.viscous), evaluate adds the skin-friction force and moment
of every face (hipex_ros.viscous.loads) to the pressure loads and to every coefficient, and
appends VISCOUS_KEYS to the result: the friction part of each coefficient alone (same axes,
reference and sign convention as the totals, docs/interfaces.md section 1), the heating and
the nose radius R_n it used (ViscousSettings.nose_radius_m, or the mesh's estimate at the
stagnation face of each condition, hipex_ros.viscous.geometry.nose_radius).
Without settings these columns are absent: the result is today's, key for key and bit for bit.
"""

import dataclasses

import numpy as np

from hipex_ros.frames import wind_to_body
from hipex_ros.integration.result import AeroResult
from hipex_ros.viscous import viscous_sums

#: Result keys appended after POINT_KEYS when the viscous model is on, in this order.
VISCOUS_KEYS = ("CD_viscous", "CL_viscous", "CX_viscous", "CY_viscous", "CZ_viscous",
                "Cl_viscous", "Cm_viscous", "Cn_viscous", "stagnation_heat_flux_wm2",
                "max_heat_flux_wm2", "max_wall_temperature_k", "nose_radius_m")
#: The coefficients the friction adds to, in the row order of add_viscous's parts.
_PART_KEYS = ("CX", "CY", "CZ", "CD", "CYw", "CL", "Cl", "Cm", "Cn")
#: The rows of those parts that are VISCOUS_KEYS[:8], in that order.
_VISCOUS_ROWS = [_PART_KEYS.index(key[:-len("_viscous")]) for key in VISCOUS_KEYS[:8]]
_WIND_SIGNS = np.array([[-1.0], [1.0], [-1.0]])


def add_viscous(result, mesh, conditions, reference, settings, gamma=1.4, gas="perfect",
                compiled=None, t_bw=None, map_func=map, rarefied=None, cone=False,
                direction=None, assembly=None):
    """
    Return `result` (an AeroResult) with the friction loads added and VISCOUS_KEYS appended.

    Parameters
    ----------
    result : AeroResult
        The pressure result of `conditions` (C conditions).
    mesh : Mesh
        Its mesh.
    conditions : FlightConditions
        The C conditions.
    reference : Reference
        Reference area, length and moment point of the coefficients.
    settings : ViscousSettings
        The viscous model.
    gamma : float
        Ratio of specific heats.
    gas : str
        The evaluation's gas model: "equilibrium-air" makes the edge and stagnation states
        those of equilibrium air (hipex_ros.viscous.equilibrium) whatever settings.gas says.
    compiled : bool or None
        The compiled per-face kernel (hipex_ros.viscous.compiled), as evaluate's `compiled`.
    t_bw : (C, 3, 3) float or None
        frames.wind_to_body of the conditions when the caller has it.
    map_func : callable
        The map of the blocks (evaluate's: its worker threads' map).
    rarefied : hipex_ros.rarefied.FlowState or None
        The conditions' rarefied state: where the bridge weight b > 0, the friction is
        (1 - b) of the continuum one (the free-molecular shear is in the pressure result),
        the stagnation and largest heat fluxes (1 - b) of the continuum ones plus b of the
        free-molecular stagnation flux (its largest), and a radiative-equilibrium wall the
        temperature radiating that largest flux.
    cone : bool
        The pressure law is a tangent-cone one (methods.tangent_cone.CONE_METHODS): the
        windward faces' edge state is the cone surface's (viscous.edge_state).
    direction : (C, 3) float or None
        The airspeed directions in body axes when the caller has them (T_BW's first column).
    assembly : module or None
        integration.compiled_assembly where evaluate assembled `result` compiled: the
        coefficients with friction are then summed by its `friction_rows` (the same algebra).

    Returns
    -------
    AeroResult
        A new result: CX..Cn, CD, CYw, CL, force_n and moment_nm include friction; the
        VISCOUS_KEYS columns (C,) follow POINT_KEYS.

    """
    if gas != "perfect" and settings.gas != gas:
        settings = dataclasses.replace(settings, gas=gas)
    if direction is None:
        if t_bw is None:
            t_bw = wind_to_body(conditions.alpha_rad, conditions.beta_rad)
        direction = np.ascontiguousarray(t_bw[:, :, 0])
    sums = viscous_sums(mesh, conditions, direction, settings, reference.moment_ref_m, gamma,
                        map_func=map_func, compiled=compiled, cone=cone)
    keep = None
    if rarefied is not None and np.any(rarefied.weight > 0.0):
        keep = 1.0 - rarefied.weight
        sums = sums._replace(force_n=sums.force_n * keep[:, None] + 0.0,  # (no -0.0)
                             moment_nm=sums.moment_nm * keep[:, None] + 0.0)
    columns = dict(result._columns)  # the AeroResult's dict, in POINT_KEYS order
    if assembly is not None:
        rows = assembly.friction_rows(result, sums.force_n, sums.moment_nm, conditions,
                                      reference, _PART_KEYS)
        columns.update(zip(_PART_KEYS, rows[:9]))
        columns.update(zip(VISCOUS_KEYS[:8], [rows[9 + row] for row in _VISCOUS_ROWS]))
    else:
        _add_friction(columns, sums, conditions, reference, t_bw)
    columns["stagnation_heat_flux_wm2"] = sums.stagnation_heat_flux_wm2
    columns["max_heat_flux_wm2"] = sums.max_heat_flux_wm2
    columns["max_wall_temperature_k"] = sums.max_wall_temperature_k
    columns["nose_radius_m"] = np.asarray(sums.nose_radius_m, dtype=float)
    if keep is not None:
        _bridge_heating(columns, keep, rarefied, settings)
    return AeroResult(columns, force_n=result.force_n + sums.force_n,
                      moment_nm=result.moment_nm + sums.moment_nm)


def _add_friction(columns, sums, conditions, reference, t_bw):
    """The friction coefficients added to `columns` and VISCOUS_KEYS[:8] set (numpy), in place."""
    if t_bw is None:
        t_bw = wind_to_body(conditions.alpha_rad, conditions.beta_rad)
    scale = conditions.dynamic_pressure_pa * reference.area_m2
    # (9, C): CX CY CZ, CD CYw CL (wind axes, CD = -X_w, CL = -Z_w), Cl Cm Cn, one row each
    parts = np.empty((9, scale.shape[0]))
    body = sums.force_n / scale[:, None]
    parts[:3] = body.T
    parts[3:6] = np.matmul(body[:, None, :], t_bw)[:, 0, :].T
    parts[3:6] *= _WIND_SIGNS
    parts[6:] = (sums.moment_nm / (scale * reference.length_m)[:, None]).T
    for key, row in zip(_PART_KEYS, parts):
        columns[key] = columns[key] + row
    columns.update(zip(VISCOUS_KEYS[:8], [parts[row] for row in _VISCOUS_ROWS]))


def _bridge_heating(columns, keep, rarefied, settings):
    """The heating columns bridged with the free-molecular flux (add_viscous), in place."""
    from hipex_ros.viscous.wall_temperature import radiative_equilibrium_temperature
    flux = rarefied.weight * rarefied.stagnation_heat_flux_wm2
    for key in ("stagnation_heat_flux_wm2", "max_heat_flux_wm2"):
        columns[key] = keep * columns[key] + flux
    if settings.wall_temperature_k is None:
        thin = rarefied.weight > 0.0
        columns["max_wall_temperature_k"] = np.where(thin, radiative_equilibrium_temperature(
            columns["max_heat_flux_wm2"], settings.emissivity), columns["max_wall_temperature_k"])


#: The per-face viscous fields of `viscous_face_fields`, as in integration/fields.py.
VISCOUS_FIELDS = ("cf", "shear_pa", "heat_flux_wm2", "wall_temperature_k")


def viscous_face_fields(mesh, conditions, settings, gamma=1.4, gas="perfect",
                        cone=False) -> dict:
    """
    Per-face skin friction, shear (Pa), heat flux (W/m^2) and wall temperature (K), 1 condition.

    "cf" is the wall shear on the freestream dynamic pressure, tau_w / q_inf (as Cp is), for
    the surface pictures and VTK files (hipex_ros.output); hipex_ros.viscous.loads.

    Parameters
    ----------
    mesh : Mesh
        Body mesh of F faces.
    conditions : FlightConditions
        Exactly one flight condition.
    settings : ViscousSettings
        The viscous model.
    gamma : float
        Ratio of specific heats.
    gas : str
        The gas model, as in `add_viscous`.
    cone : bool
        A tangent-cone pressure law, as in `add_viscous`.

    Returns
    -------
    dict
        VISCOUS_FIELDS to (F,) float arrays.

    """
    from hipex_ros.errors import HipexError
    from hipex_ros.viscous import loads
    if len(conditions) != 1:
        raise HipexError(f"viscous_face_fields takes one flight condition, got {len(conditions)}")
    if gas != "perfect" and settings.gas != gas:
        settings = dataclasses.replace(settings, gas=gas)
    direction = np.ascontiguousarray(wind_to_body(conditions.alpha_rad,
                                                  conditions.beta_rad)[:, :, 0])
    cond, _ = loads.prepare(mesh, conditions, direction, settings, gamma)
    step = loads.BLOCK_ELEMENTS
    parts = [loads.face_values(mesh, slice(f0, min(mesh.n_faces, f0 + step)), direction, cond,
                               settings, gamma, cone and settings.gas == "perfect")[:3]
             for f0 in range(0, mesh.n_faces, step)]
    shear, flux, wall = (np.concatenate([p[k][0] for p in parts]) for k in range(3))
    return {"cf": shear / conditions.dynamic_pressure_pa[0], "shear_pa": shear,
            "heat_flux_wm2": flux, "wall_temperature_k": wall}
