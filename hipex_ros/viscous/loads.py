"""
Skin friction loads, convective heating and wall temperature of a mesh, for batches.

Per condition and face (hipex_ros.viscous modules name the sources): the edge state
(edge_state), the running length (geometry), laminar below the transition Reynolds number on
the running length at the edge state, turbulent above it; wall shear and heat-transfer
coefficient by the reference-temperature method (reference_temperature).  On the nose cap
(the windward faces on the sphere fitted about the stagnation face, geometry.nose_sphere and
cap_faces: an arc R_n phi <= pi R_n / 2 from the stagnation point along the sphere) the heat
flux is Lees' distribution, at the angle phi = pi/2 - theta from the stagnation point, times
the stagnation-point value of ViscousSettings.heating (stagnation; its heat-transfer
coefficient taken at the stagnation wall temperature); elsewhere, sharp leading edges
included, the flat-plate value along the running length.  A body with no blunt nose (no
sphere fitted) has no cap: then stagnation_heat_flux_wm2 is the largest face flux, that of
its sharpest leading edge, unless a nose radius is given.  The wall temperature is
ViscousSettings.wall_temperature_k or the radiative-equilibrium value of each face
(wall_temperature), the shear and flux re-evaluated at it OUTER_PASSES times.

The shear acts along the face's tangential flow direction -t, t = (d - (d . n) n) / cos theta
(d the direction of flight: the air moves along -d), so with w = tau / cos theta its force is
-(d sum(w A) - sum(w sin theta n A)) and its moment about r_ref
-((sum w A (c - r_ref)) x d - sum(w sin theta (c - r_ref) x n A)): matrix products over
blocks of conditions x faces, in the sign convention of hipex_ros.integration.forces.  Body
rates are ignored (the direction of flight of the condition).
"""

import functools
from typing import NamedTuple, Optional

import numpy as np

from hipex_ros.viscous import compiled as compiled_path, equilibrium, geometry, stagnation
from hipex_ros.viscous.edge_state import edge_state, EdgeState, stagnation_state
from hipex_ros.viscous.reference_temperature import (plate_at_wall, recovery_factor,
                                                     recovery_temperature,
                                                     reference_temperature,
                                                     viscosity)
from hipex_ros.viscous.transition import reference_reynolds, within_face_ratios
from hipex_ros.viscous.wall_temperature import (OUTER_PASSES, radiative_equilibrium,
                                                STAGNATION_PASSES)

#: Conditions x faces elements per block.
BLOCK_ELEMENTS = 1 << 16


class ViscousSums(NamedTuple):
    """Batch results: force (C, 3) N and moment (C, 3) N m (body FRD), heating, R_n (C,)."""

    force_n: np.ndarray
    moment_nm: np.ndarray
    stagnation_heat_flux_wm2: np.ndarray
    max_heat_flux_wm2: np.ndarray
    max_wall_temperature_k: np.ndarray
    nose_radius_m: np.ndarray      # the R_n of the stagnation heating (given or estimated)


class _Condition(NamedTuple):
    """Per-condition inputs of a block, each (C, 1)."""

    mach: np.ndarray
    temperature_k: np.ndarray
    pressure_pa: np.ndarray
    lead: np.ndarray
    length: np.ndarray
    cap_radius: np.ndarray         # the nose sphere's radius, m (NaN: no blunt nose)
    stag_conductance: np.ndarray   # H_s at the stagnation wall temperature
    stag_wall: np.ndarray          # the stagnation wall temperature, K
    stag: EdgeState
    cap_centre: np.ndarray         # (C, 3) the nose sphere's centre, m
    velocity: np.ndarray           # free-stream speed, m/s


def _stagnation_conductance(settings, stag, pressure, density, velocity, radius, wall, gamma):
    """H_s = q_s / (T_0 - T_w) of the heating correlation (stagnation, equilibrium modules)."""
    if settings.gas == "equilibrium-air":  # stag: an equilibrium.Stagnation
        if settings.heating == "fay-riddell":
            flux = equilibrium.fay_riddell_flux(stag, pressure, wall, radius, settings.prandtl)
        else:
            flux = (stagnation.sutton_graves(density, velocity, radius)
                    * equilibrium.hot_wall_factor(stag, wall))
        return equilibrium.per_kelvin(flux, stag, wall)
    if settings.heating == "fay-riddell":
        return stagnation.fay_riddell_conductance(stag, pressure, wall, radius,
                                                  settings.prandtl, gamma)
    return stagnation.sutton_graves(density, velocity, radius) / stag.temperature_k


def _stagnation_point(settings, t0, h_s_of_wall):
    """Stagnation wall temperature, hot-wall heat flux and H_s (C,) of the settings, T_0 (C,)."""
    if settings.wall_temperature_k is not None:
        wall = np.full(np.shape(t0), float(settings.wall_temperature_k))
    else:
        wall = 0.5 * t0
        h_s = h_s_of_wall(wall)
        # Sutton-Graves in a perfect gas: H_s = q_s / T_0 does not depend on the wall, so every
        # pass gives the same wall: one is enough (the same bits)
        fixed_h = settings.heating == "sutton-graves" and settings.gas == "perfect"
        for n in range(1 if fixed_h else STAGNATION_PASSES):
            wall = radiative_equilibrium(h_s if n == 0 else h_s_of_wall(wall), t0,
                                         settings.emissivity)
        if fixed_h:
            return wall, h_s * (t0 - wall), h_s
    h_s = h_s_of_wall(wall)
    return wall, h_s * (t0 - wall), h_s


class ConditionGeometry(NamedTuple):
    """What each condition takes from the vehicle's mesh (`condition_geometry`), each (C,)."""

    lead: np.ndarray               # upstream-most vertex projection, m
    length: np.ndarray             # body length along the flow, m
    radius: np.ndarray             # the R_n of the stagnation heating, m
    nose_radius_m: np.ndarray      # the R_n reported: given, fitted, or NaN (no blunt nose)
    cap_centre: np.ndarray         # (C, 3) centre of the nose sphere, m (NaN: no nose)
    cap_radius: np.ndarray         # its radius, m (NaN: no nose)


def condition_geometry(mesh, direction, settings) -> ConditionGeometry:
    """
    Per condition: the leading point, body length, nose radius and nose sphere of the vehicle.

    The vehicle is settings.vehicle (the union mesh of an assembly: its components share one
    boundary layer and one stagnation point), else `mesh`.  lead, length (geometry.leading_
    offsets of the convex hull); the stagnation face, most normal to the flow (the first of
    ties), and its nose sphere (geometry.nose_sphere); the heating radius is the given one,
    else the sphere's, else (no blunt nose, none given: it then only starts the wall
    iteration) the vehicle's largest extent.  The numpy path's; the compiled one forms the
    same in viscous.stagnation_kernel.condition_table.
    """
    vehicle = settings.vehicle if settings.vehicle is not None else mesh
    lead, length = geometry.leading_offsets(geometry.hull_of(vehicle), direction)
    if direction.shape[0] * vehicle.n_faces <= geometry.BLOCK:  # one block (the live case)
        stag_face = (direction @ vehicle.normals.T).argmax(axis=1)
    else:
        stag_face = np.empty(direction.shape[0], dtype=np.int64)
        for rows in geometry._blocks(direction.shape[0], vehicle.n_faces):
            stag_face[rows] = (direction[rows] @ vehicle.normals.T).argmax(axis=1)
    fitted, centre = geometry.nose_sphere(vehicle, stag_face)
    if settings.nose_radius_m is not None:
        reported = np.full(direction.shape[0], float(settings.nose_radius_m))
        radius = reported
    else:
        reported = fitted
        radius = np.where(np.isnan(fitted), geometry.largest_extent(vehicle), fitted)
    return ConditionGeometry(lead, length, radius, reported, centre, fitted)


def prepare(mesh, conditions, direction, settings, gamma, per_condition=None):
    """Per-condition quantities of `face_values` (C rows) and the stagnation heating (C,)."""
    geo = condition_geometry(mesh, direction, settings) if per_condition is None else per_condition
    radius = geo.radius
    mach, temperature, pressure = (conditions.mach, conditions.temperature_k,
                                   conditions.pressure_pa)
    density, velocity = conditions.density_kgm3, conditions.velocity_mps
    if settings.gas == "equilibrium-air":
        stag = equilibrium.stagnation_point(pressure, temperature, velocity)
    else:
        stag = stagnation_state(mach, temperature, pressure, gamma, settings.gas)

    def h_s(wall):
        return _stagnation_conductance(settings, stag, pressure, density, velocity, radius,
                                       wall, gamma)

    wall_s, q_s, h_wall = _stagnation_point(settings, stag.temperature_k, h_s)
    zero = np.zeros(direction.shape[0])
    col = (lambda a: np.asarray(a, dtype=float)[:, None])
    cond = _Condition(col(mach), col(temperature), col(pressure), col(geo.lead),
                      col(geo.length), col(geo.cap_radius), col(h_wall), col(wall_s),
                      EdgeState(*(col(f) for f in stag[:3]), col(zero), col(zero)),
                      geo.cap_centre, col(velocity))
    return cond, q_s


def face_values(mesh, faces, direction, cond, settings, gamma, cone=False):
    """
    Per-face shear (Pa), heat flux (W/m^2), wall temperature (K), Cf_e, of C x F faces.

    `faces` is a slice of the mesh faces, `direction` (C, 3), `cond` the rows of `prepare`;
    `cone`: the cone surface's edge state (edge_state; not for equilibrium air).
    Also returns sin(theta) and cos(theta) (C, F).  Each face is laminar up to its
    transition length and turbulent beyond (within_face_ratios): its shear is the sum of
    the two laws' parts, each at its own recovery and reference temperature, and its heat
    flux sum_k H_k r_k (T_r,k - T_w), so that the face's conductance is H = sum_k H_k r_k
    and its drive T_d = sum_k H_k r_k T_r,k / H.
    """
    sin_t = np.clip(direction @ mesh.normals[faces].T, -1.0, 1.0)
    cos_t = np.sqrt(1.0 - sin_t * sin_t)
    if settings.gas == "equilibrium-air":
        air = equilibrium.edge(cond.temperature_k, cond.pressure_pa, cond.velocity, sin_t)
        edge = EdgeState(*air[:4], equilibrium.frozen_mach(air))
    else:
        edge = edge_state(cond.mach, cond.temperature_k, cond.pressure_pa, sin_t, gamma,
                          settings.gas, cone)
    x = geometry.running_length(direction @ mesh.centroids[faces].T, cond.lead, cond.length,
                                cos_t)
    reynolds = edge.density_kgm3 * edge.velocity_mps * x / viscosity(edge.temperature_k)
    nose = np.nonzero(geometry.cap_faces(mesh, faces, cond.cap_centre, cond.cap_radius, sin_t))
    rows = nose[0]
    # Lees' ratio on the nose faces only (phi = pi/2 - theta from the stagnation point)
    cos_phi = sin_t[nose]   # phi = pi/2 - theta: cos(phi) = sin(theta), sin(phi) = cos(theta)
    # phi = atan2(sin phi, cos phi) with sin phi = cos theta = sqrt(1 - s^2) as computed:
    # consistent with the sin(phi) Lees' ratio takes (arccos(s) is not, by up to 1e-11 of
    # the ratio on faces nearly normal to the flow, where 1 - s^2 loses digits)
    sin_phi = cos_t[nose]
    nose_conductance = (stagnation.lees_distribution(np.arctan2(sin_phi, cos_phi),
                                                     cond.mach[rows, 0], gamma, sin_phi, cos_phi)
                        * cond.stag_conductance[rows, 0])
    nose_drive = cond.stag.temperature_k[rows, 0]

    regimes = []   # laminar, turbulent: (turbulent flag, recovery T, T* base or h_r)
    for turbulent in (False, True):
        factor = recovery_factor(turbulent, settings.prandtl)
        if settings.gas == "equilibrium-air":
            recovery_h, recovery = equilibrium.recovery_state(air, factor)
            regimes.append((turbulent, recovery, recovery_h))
        else:
            recovery = recovery_temperature(edge.temperature_k, edge.mach, factor, gamma)
            regimes.append((turbulent, recovery, reference_temperature(edge.temperature_k,
                                                                       0.0, recovery)))
    # the turbulent law's Re* on x at the given wall or the turbulent first guess
    law_wall = (np.minimum(cond.stag_wall, regimes[1][1]) if settings.wall_temperature_k
                is None else np.full(sin_t.shape, float(settings.wall_temperature_k)))
    star = reference_reynolds(air if settings.gas == "equilibrium-air" else edge,
                              regimes[1][2], law_wall, x, settings.gas)
    ratios = within_face_ratios(mesh, faces, direction, cond.lead, cos_t, x, reynolds,
                                settings.transition_reynolds, star)
    regimes = [regime + (ratio,) for regime, ratio in zip(regimes, ratios)]
    # first guess of a radiative wall: the stagnation wall, capped by the recovery of the
    # regime of the larger part
    mostly_turbulent = ratios[1] > ratios[0]
    guess = None if settings.wall_temperature_k is not None else np.minimum(
        cond.stag_wall, np.where(mostly_turbulent, regimes[1][1], regimes[0][1]))

    def heating(wall):
        parts = []
        for turbulent, recovery, base, ratio in regimes:
            if settings.gas == "equilibrium-air":
                shear, conductance = equilibrium.plate(air, base, recovery, wall, x,
                                                       turbulent, settings.prandtl)
            else:
                shear, conductance = plate_at_wall(base, edge.pressure_pa, edge.velocity_mps,
                                                   wall, x, turbulent, settings.prandtl,
                                                   gamma)
            parts.append((shear * ratio, conductance * ratio))
        (shear, h_lam), (shear_turb, h_turb) = parts
        shear += shear_turb
        conductance = h_lam + h_turb
        with np.errstate(divide="ignore", invalid="ignore"):
            share = np.where(conductance > 0.0, h_turb / conductance, mostly_turbulent)
        drive = regimes[0][1] + (regimes[1][1] - regimes[0][1]) * share
        conductance[nose] = nose_conductance
        drive[nose] = nose_drive
        return shear, conductance, drive

    if settings.wall_temperature_k is not None:
        wall = np.full(sin_t.shape, float(settings.wall_temperature_k))
    else:  # OUTER_PASSES of (coefficients at the wall) -> radiative-equilibrium wall
        wall = guess
        for _ in range(OUTER_PASSES):
            _, conductance, drive = heating(wall)
            wall = radiative_equilibrium(conductance, drive, settings.emissivity)
    shear, conductance, drive = heating(wall)
    with np.errstate(divide="ignore", invalid="ignore"):
        cf = shear / (0.5 * edge.density_kgm3 * edge.velocity_mps ** 2)
    flux = conductance * (drive - wall)
    return shear, flux, wall, cf, sin_t, cos_t


def _face_geometry(mesh, moment_ref_m):
    """Cached per mesh: n A, (c - r_ref) A and (c - r_ref) x n A, each (F, 3)."""
    x, y, z = moment_ref_m
    key = ("viscous", float(x), float(y), float(z))
    value = mesh._cache.get(key)
    if value is None:
        r = mesh.centroids - np.asarray(moment_ref_m, dtype=float)
        n_area = mesh.normals * mesh.areas[:, None]
        value = (n_area, r * mesh.areas[:, None], np.cross(r, n_area))
        mesh._cache[key] = value
    return value


def weight_sums(mesh, faces, d, w, ws, face_geometry):
    """
    Friction force and moment parts of a block from the weights w = tau / cos theta (c, f).

    d sum(w A) - sum(w sin theta n A) and (sum w A r) x d - sum(w sin theta r x n A), the
    module docstring's matrix products (the block negates them: the shear acts along -t).
    """
    n_area, r_area, r_cross_n = face_geometry
    return (d * (w @ mesh.areas[faces])[:, None] - ws @ n_area[faces],
            np.cross(w @ r_area[faces], d) - ws @ r_cross_n[faces])


def _numpy_block(mesh, cond, direction, settings, gamma, face_geometry, cone, bounds):
    """One block of conditions x faces, numpy: rows, friction force, moment, max flux, max wall."""
    rows, faces = bounds
    part = _Condition(*(f[rows] if not isinstance(f, EdgeState)
                        else EdgeState(*(g[rows] for g in f)) for f in cond))
    d = direction[rows]
    shear, flux, wall, _, sin_t, cos_t = face_values(mesh, faces, d, part, settings, gamma,
                                                     cone)
    w = np.where(cos_t > 1e-9, shear / np.maximum(cos_t, 1e-9), 0.0)  # tau / cos theta
    force, moment = weight_sums(mesh, faces, d, w, w * sin_t, face_geometry)
    return rows, -force, -moment, flux.max(axis=1), wall.max(axis=1)  # (shear along -t)


def viscous_sums(mesh, conditions, direction, settings, moment_ref_m, gamma=1.4,
                 block_elements=BLOCK_ELEMENTS, map_func=map,
                 compiled: Optional[bool] = None, cone: bool = False) -> ViscousSums:
    """
    Friction force and moment, stagnation and largest heat flux, largest wall temperature.

    Parameters
    ----------
    mesh : Mesh
        Body mesh of F faces.
    conditions : FlightConditions
        C conditions.
    direction : (C, 3) float
        Freestream direction in body axes.
    settings : ViscousSettings
        The viscous model.
    moment_ref_m : (3,) float
        Moment reference point, m.
    gamma : float
        Ratio of specific heats.
    block_elements : int
        Conditions x faces elements per block.
    map_func : callable
        map(function, blocks) that runs the independent blocks (e.g. a thread pool's map;
        numpy releases the GIL in its kernels); the builtin map runs them in turn.
    compiled : bool or None
        The compiled per-face kernel (hipex_ros.viscous.compiled): True, False, or None =
        only for large evaluations; the same results to rounding either way.
    cone : bool
        The edge state of the cone surface on attached windward faces (edge_state: a
        tangent-cone pressure law); the numpy path (the compiled kernel is the wedge's).

    Returns
    -------
    ViscousSums
        Force (C, 3) N, moment (C, 3) N m about moment_ref_m (body FRD), and (C,) heating.

    """
    n_cond, n_face = direction.shape[0], mesh.n_faces
    face_geometry = _face_geometry(mesh, moment_ref_m)
    kernels = (None if cone and settings.gas == "perfect"
               else compiled_path.kernel_module(settings, n_cond * n_face, compiled))
    if kernels is not None:  # smaller blocks: a single condition on a large mesh uses threads
        block_elements = compiled_path.block_elements(n_cond * n_face, block_elements)
    face_step = min(n_face, max(256, block_elements))
    face_step = -(-n_face // -(-n_face // face_step))  # equal face blocks, no small remainder
    cond_step = max(1, block_elements // face_step)
    blocks = [(slice(c0, min(n_cond, c0 + cond_step)), slice(f0, min(n_face, f0 + face_step)))
              for c0 in range(0, n_cond, cond_step) for f0 in range(0, n_face, face_step)]

    if kernels is not None:  # (the vehicle's geometry compiled too)
        block, q_s, nose_radius = compiled_path.block_function(
            kernels, mesh, conditions, direction, settings, gamma, face_geometry)
    else:
        per_condition = condition_geometry(mesh, direction, settings)
        nose_radius = per_condition.nose_radius_m
        cond, q_s = prepare(mesh, conditions, direction, settings, gamma, per_condition)
        block = functools.partial(_numpy_block, mesh, cond, direction, settings, gamma,
                                  face_geometry, cone and settings.gas == "perfect")

    if len(blocks) == 1:  # one block (the live case): its results are the sums
        _, part_force, part_moment, part_q, part_t = block(blocks[0])
        return ViscousSums(part_force, part_moment, _stagnation_flux(q_s, part_q, nose_radius),
                           part_q, part_t, nose_radius)
    force = np.zeros((n_cond, 3))
    moment = np.zeros((n_cond, 3))
    max_q = np.full(n_cond, -np.inf)
    max_t = np.full(n_cond, -np.inf)
    for rows, part_force, part_moment, part_q, part_t in map_func(block, blocks):
        force[rows] += part_force
        moment[rows] += part_moment
        np.maximum(max_q[rows], part_q, out=max_q[rows])
        np.maximum(max_t[rows], part_t, out=max_t[rows])
    return ViscousSums(force, moment, _stagnation_flux(q_s, max_q, nose_radius), max_q, max_t,
                       nose_radius)


def _stagnation_flux(q_s, max_q, nose_radius_m):
    """
    The stagnation_heat_flux_wm2 column (C,): q_s of the nose, or its sharpest edge's flux.

    Without a blunt nose (nose_radius_m NaN: none fitted, none given) the flat-plate law holds
    up to the leading edges, whose face means are the largest fluxes of the body: the column
    is then max_heat_flux_wm2, the face mean at the sharpest leading edge.
    """
    return np.where(np.isnan(nose_radius_m), max_q, q_s)
