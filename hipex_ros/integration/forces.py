"""
Integration of face pressures into force and moment coefficients, for batches of conditions.

Per face i with outward unit normal n_i, area A_i and centroid c_i (docs/interfaces.md section 1):
F = -q sum(Cp_i n_i A_i) and M = sum((c_i - r_ref) x F_i).  Both sums are one matrix product of
the (C, F) Cp array with the (F, 6) array [n_i A_i, (c_i - r_ref) x n_i A_i], computed in blocks
of conditions x faces so that memory stays bounded for meshes of millions of faces.
"""

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
import math
import os
import threading
from typing import Optional, TYPE_CHECKING

import numpy as np

from hipex_ros.errors import HipexError, plain
from hipex_ros.frames import wind_to_body
from hipex_ros.integration import cones, extremes, fused_sums, rates
from hipex_ros.integration.result import AeroResult, RAREFIED_KEYS
from hipex_ros.integration.face_cache import face_loads as _face_loads, face_pairs as _face_pairs
from hipex_ros.integration.temperature import check_gas, condition_temperatures
from hipex_ros.methods.compose import pressure_law
from hipex_ros.methods.kernels import fused_law
from hipex_ros.methods.tangent_cone import CONE_METHODS
from hipex_ros.rarefied import flow_state

if TYPE_CHECKING:  # annotations only: no import cycle at run time
    from hipex_ros.freestream import FlightConditions
    from hipex_ros.geometry import Mesh
    from hipex_ros.rarefied import RarefiedSettings
    from hipex_ros.viscous import ViscousSettings

#: Elements (conditions x faces) per block: 2^16 float64 = 512 KiB, so that a block and the
#: few temporaries of a Cp law stay in a core's L2 cache (3x faster than 2^18 for
#: tangent-wedge on this machine, benchmarks/bench_engine.py).
BLOCK_ELEMENTS = 1 << 16
#: Conditions a block spans at least (when there are as many): face data reused in cache.
CONDITIONS_PER_BLOCK = 4
#: Up to this many conditions in a block, a method with Cp = 0 in shadow runs on lit faces only.
FEW_CONDITIONS = 8


@dataclass(frozen=True)
class Reference:
    """
    Reference area (m^2) and length (m) of the coefficients, and the moment reference point.

    Parameters
    ----------
    area_m2 : float
        Reference area S, m^2, > 0.
    length_m : float
        Reference length L of the moment coefficients and the Reynolds number, m, > 0.
    moment_ref_m : (3,) float
        Moment reference point, body FRD, m.

    """

    area_m2: float
    length_m: float = 1.0
    moment_ref_m: tuple = (0.0, 0.0, 0.0)

    def __post_init__(self):
        """Check that the reference quantities are positive and finite."""
        for name in ("area_m2", "length_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise HipexError(f"reference {name} must be a positive number, "
                                 f"got {plain(value)}")
        point = np.asarray(self.moment_ref_m, dtype=float)
        if point.shape != (3,) or not np.all(np.isfinite(point)):
            raise HipexError(f"moment reference must be 3 finite numbers, "
                             f"got {plain(self.moment_ref_m)}")


_POOL = []
_POOL_LOCK = threading.Lock()


def _thread_pool():
    """The shared worker pool of `evaluate` (HIPEX_THREADS threads, default: usable cores)."""
    with _POOL_LOCK:
        if _POOL:
            return _POOL[0]
        threads = int(os.environ.get("HIPEX_THREADS", "0")) or len(os.sched_getaffinity(0))
        _POOL.append(ThreadPoolExecutor(max_workers=max(1, threads),
                                        thread_name_prefix="hipex-evaluate"))
        return _POOL[0]


def _dense_sums(direction, mach, k, law, gamma, loads, normals_t, areas, block_elements,
                compiled=None):
    """
    Face-by-face sums [n A, r x n A] Cp (C, 6), max Cp, max sin(theta), detached count and area.

    Also the faces of the largest Cp and of the largest sin(theta) (C,) (the first such face;
    extremes.steepest_faces), and the count of faces floored at vacuum (C,) (a `signed` law,
    methods/compose.py, takes sin(theta) unclipped).  The conditions x faces array is cut
    into blocks of about `block_elements` elements, run on the thread pool; a law with a
    compiled kernel (methods.kernels.fused_law) runs it on each block in place of its `cp`.
    """
    n_cond, n_face = direction.shape[0], normals_t.shape[1]
    fused = None if k is not None else fused_law(law, n_cond * n_face, compiled)
    if fused is not None:  # the compiled driver: no (c, f) array
        return fused_sums.dense_sums(fused, direction, fused.constants(mach, gamma),
                                     law.zero_in_shadow, fused_sums.transposed_loads(loads),
                                     normals_t, areas, block_elements, _thread_pool().map)
    detached_count = np.zeros(n_cond, dtype=np.int64)
    detached_area = np.zeros(n_cond)
    floored_count = np.zeros(n_cond, dtype=np.int64)
    # A block spans at least CONDITIONS_PER_BLOCK conditions (when there are as many), so
    # that the face data of a large mesh, read from memory once, serves several conditions.
    face_step = min(n_face, max(1024, block_elements // min(n_cond, CONDITIONS_PER_BLOCK)))
    face_step = -(-n_face // -(-n_face // face_step))  # equal face blocks, no small remainder
    cond_step = max(1, block_elements // face_step)
    blocks = [(c0, min(n_cond, c0 + cond_step), f0, min(n_face, f0 + face_step))
              for f0 in range(0, n_face, face_step) for c0 in range(0, n_cond, cond_step)]

    def block(bounds):
        c0, c1, f0, f1 = bounds
        sin_theta = direction[c0:c1] @ normals_t[:, f0:f1]
        top, top_face = extremes.row_max(sin_theta, f0)
        if not law.signed:
            np.maximum(sin_theta, 0.0, out=sin_theta)
        if k is not None:  # Cp = k sin^2(theta): sum sin^2 n A, scale the (c, 6) sums by k
            np.square(sin_theta, out=sin_theta)
            kc = k[c0:c1]
            return (bounds, (sin_theta @ loads[f0:f1]) * kc[:, None],
                    kc * np.square(np.maximum(top, 0.0)), top, top_face, top_face, None, None,
                    None)
        face_loads, face_areas = loads[f0:f1], areas[f0:f1]
        columns = None
        if law.zero_in_shadow and c1 - c0 <= FEW_CONDITIONS:
            # Few conditions (the live case): the law runs on the faces some condition sees.
            columns = np.flatnonzero(sin_theta.max(axis=0) > 0.0)
            sin_theta, face_loads, face_areas = (sin_theta[:, columns], face_loads[columns],
                                                 face_areas[columns])
        cp, detached, *floored = law.cp(sin_theta, mach[c0:c1, None], gamma)
        floored = np.count_nonzero(floored[0], axis=1) if floored else None
        count = area = None
        if detached is not None:
            rows, cols = np.nonzero(detached)
            if rows.size:
                count = np.bincount(rows, minlength=c1 - c0)
                area = np.bincount(rows, weights=face_areas[cols], minlength=c1 - c0)
        top_cp, cp_face = extremes.max_cp_faces(cp, f0, columns, top_face, law.zero_in_shadow)
        return bounds, cp @ face_loads, top_cp, top, cp_face, top_face, count, area, floored

    if len(blocks) == 1:  # one block (the live case): its results are the sums
        _, part, part_cp, part_sin, cp_face, sin_face, count, area, floored = block(blocks[0])
        return extremes.FaceSums(part, part_cp, part_sin,
                                 detached_count if count is None else count,
                                 detached_area if area is None else area, cp_face, sin_face,
                                 floored_count if floored is None else floored)
    # Blocks are independent: numpy releases the GIL in its kernels, so threads use the cores.
    # The partial results are reduced here, in one thread.
    pool = _thread_pool()
    sums = np.zeros((n_cond, 6))
    max_cp = np.full(n_cond, -np.inf)
    max_sin = np.full(n_cond, -np.inf)
    cp_faces = np.zeros(n_cond, dtype=np.int64)
    sin_faces = np.zeros(n_cond, dtype=np.int64)
    for (c0, c1, _, _), part, part_cp, part_sin, cp_face, sin_face, count, area, floored in \
            pool.map(block, blocks):
        sums[c0:c1] += part
        extremes.merge_max(max_cp[c0:c1], cp_faces[c0:c1], part_cp, cp_face)
        extremes.merge_max(max_sin[c0:c1], sin_faces[c0:c1], part_sin, sin_face)
        if count is not None:
            detached_count[c0:c1] += count
            detached_area[c0:c1] += area
        if floored is not None:
            floored_count[c0:c1] += floored
    return extremes.FaceSums(sums, max_cp, max_sin, detached_count, detached_area, cp_faces,
                             sin_faces, floored_count)


def _still_sums(mesh, direction, mach, k, law, gamma, loads, normals_t, block_elements,
                compiled=None):
    """The sums of conditions without body rates: direction cones or face by face."""
    n_cond = direction.shape[0]
    if k is not None and n_cond >= cones.MIN_CONE_CONDITIONS:
        # Many conditions of a Cp = k sin^2(theta) law: exact sums by direction cones, the
        # conditions of small cones face by face.
        index, cone_sum, top, top_face, dense = cones.cone_sums(direction, normals_t,
                                                                _face_pairs(mesh), loads)
        sums = np.empty((n_cond, 6))
        max_cp, max_sin = np.empty(n_cond), np.empty(n_cond)
        detached_count, detached_area = np.zeros(n_cond, dtype=np.int64), np.zeros(n_cond)
        cp_face, sin_face = np.empty(n_cond, dtype=np.int64), np.empty(n_cond, dtype=np.int64)
        floored = np.zeros(n_cond, dtype=np.int64)  # Cp = k sin^2 laws have the zero shadow
        sums[index] = cone_sum * k[index, None]
        max_sin[index] = top
        max_cp[index] = k[index] * np.square(np.maximum(top, 0.0))
        cp_face[index] = sin_face[index] = top_face  # Cp = k sin^2: the steepest face
        if dense.size:
            parts = _dense_sums(direction[dense], mach[dense], k[dense], law, gamma, loads,
                                normals_t, mesh.areas, block_elements, compiled)
            for column, part in zip((sums, max_cp, max_sin, detached_count, detached_area,
                                     cp_face, sin_face, floored), parts):
                column[dense] = part
        return extremes.FaceSums(sums, max_cp, max_sin, detached_count, detached_area, cp_face,
                                 sin_face, floored)
    return _dense_sums(direction, mach, k, law, gamma, loads, normals_t, mesh.areas,
                       block_elements, compiled)


def _pressure_parts(mesh, conditions, direction, mach, law, gamma, loads, normals_t,
                    reference, block_elements, compiled):
    """The FaceSums of continuum conditions: still ones (`_still_sums`), spinning (rates.py)."""
    spin = rates.spinning(conditions)  # conditions with body rates: face by face (rates.py)
    still = slice(None) if spin is None else ~spin
    parts = None
    if spin is None or np.count_nonzero(spin) < spin.size:  # (some conditions do not spin)
        k = None if law.sin2_coefficient is None else law.sin2_coefficient(mach[still], gamma)
        parts = _still_sums(mesh, direction[still], mach[still], k, law, gamma, loads,
                            normals_t, block_elements, compiled)
    if spin is not None:
        every = parts is None  # (every condition spins: no subset to take)
        parts = rates.merge(spin, parts, rates.rate_sums(
            mesh, conditions if every else conditions[spin], direction if every else
            direction[spin], law, gamma, reference.moment_ref_m, loads, block_elements,
            _thread_pool().map, compiled))
    return parts


def evaluate(mesh: "Mesh", conditions: "FlightConditions", method: str, reference: Reference,
             gamma: float = 1.4, block_elements: int = BLOCK_ELEMENTS,
             gas: str = "perfect", shadow: str = "zero",
             detached_rule: str = "newtonian",
             viscous: "ViscousSettings | None" = None,
             compiled: Optional[bool] = None,
             rarefied: "RarefiedSettings | None" = None) -> AeroResult:
    """
    Aerodynamic coefficients of `mesh` for every condition (docs/interfaces.md section 1).

    Vectorized over conditions x faces in blocks of about `block_elements` elements; with
    many conditions, a Cp = k sin^2(theta) law is summed exactly by direction cones (cones.py).
    Conditions with body rates take each face's local velocity, face by face (rates.py).

    Parameters
    ----------
    mesh : Mesh
        Body-frame mesh of F faces.
    conditions : FlightConditions
        C flight conditions.
    method : str
        Name of a registered Cp law (`hipex_ros.methods.METHODS`).
    reference : Reference
        Reference area, length and moment point.
    gamma : float
        Ratio of specific heats, > 1.
    block_elements : int
        Conditions x faces elements per block.
    gas : str
        Gas model of max_temperature_k and stagnation_temperature_k: "perfect" (gamma) or
        "equilibrium-air" (integration.temperature.condition_temperatures); the pressures
        and coefficients are the method's either way.
    shadow : str
        Shadow law of the leeward faces (methods.shadow.SHADOWS); "zero" is Cp = 0.
    detached_rule : str
        What a method with a detachment angle does beyond it (methods.detachment.RULES).
    viscous : ViscousSettings or None
        Skin friction and heating (integration/viscous_loads.py); None: inviscid.
    compiled : bool or None
        The law's compiled kernels (methods.kernels.fused_law, and rotating_law for body
        rates): True, False, or None = only for large evaluations; the same results to
        rounding either way.
    rarefied : RarefiedSettings or None
        The flow (hipex_ros.rarefied): conditions of bridge weight b > 0 take (1 - b) of
        the pressure model and b of the free-molecular law, with its shear
        (integration/rarefied.py; body rates by each point's velocity, as rates.py) and
        RAREFIED_KEYS are appended;
        None: continuum flow, today's result.

    Returns
    -------
    AeroResult
        POINT_KEYS to (C,) arrays ("method": str), `force_n` (C, 3) N and `moment_nm` (C, 3)
        N m in body FRD axes; with `viscous`, friction included and VISCOUS_KEYS appended.

    """
    law = pressure_law(method, shadow, detached_rule)
    check_gas(gas)
    gamma = float(gamma)
    if not (math.isfinite(gamma) and gamma > 1.0):
        raise HipexError(f"gamma must be a number above 1, got {plain(gamma)}")
    loads, normals_t = _face_loads(mesh, reference.moment_ref_m)
    cone = law.name in CONE_METHODS  # the cone surface's flow (methods/tangent_cone.py)
    assembly = None if cone else _compiled_assembly(compiled, gas)   # (its temperatures: wedge)
    if assembly is None:
        t_bw = wind_to_body(conditions.alpha_rad, conditions.beta_rad)  # (C, 3, 3)
        direction = np.ascontiguousarray(t_bw[:, :, 0])  # airspeed direction, body (C, 3)
    else:          # the same direction, compiled (integration/compiled_assembly.py)
        t_bw, direction = None, assembly.airspeed_directions(conditions.alpha_rad,
                                                             conditions.beta_rad)
    mach = conditions.mach

    state = None if rarefied is None else flow_state(conditions, reference.length_m, rarefied,
                                                     thin_only=True)
    thin = None if state is None or not state.weight.any() else state.weight > 0.0
    if thin is None:
        parts = _pressure_parts(mesh, conditions, direction, mach, law, gamma, loads,
                                normals_t, reference, block_elements, compiled)
    else:  # conditions in rarefied flow: the free-molecular law too (rarefied.py)
        from hipex_ros.integration.rarefied import rarefied_parts
        parts = rarefied_parts(
            mesh, conditions[thin], direction[thin], law, (method, shadow, detached_rule),
            gamma, loads, normals_t, reference.moment_ref_m,
            (state.weight[thin], state.speed_ratio[thin], state.wall_ratio[thin]),
            float(rarefied.accommodation), block_elements, _thread_pool().map, compiled)
        if not thin.all():
            rest = ~thin
            parts = rates.merge(thin, _pressure_parts(
                mesh, conditions[rest], direction[rest], mach[rest], law, gamma, loads,
                normals_t, reference, block_elements, compiled), parts)
    if assembly is not None:
        result = assembly.assemble(mesh, conditions, parts, reference, gamma, law.name)
        if state is not None:
            result = AeroResult(dict(result, **dict(zip(RAREFIED_KEYS, (  # (Kn finite: p, T > 0)
                state.knudsen_number, state.flow_regime)))), result.force_n, result.moment_nm,
                all_finite=result.finite_known())
    else:
        result = _assembled(mesh, conditions, parts, reference, gamma, gas, compiled, t_bw,
                            law.name, state)
    if viscous is None:
        return result
    from hipex_ros.integration.viscous_loads import add_viscous
    return add_viscous(result, mesh, conditions, reference, viscous, gamma, gas, compiled, t_bw,
                       map_func=_thread_pool().map, rarefied=state, cone=cone,
                       direction=direction, assembly=assembly)


def _compiled_assembly(compiled, gas):
    """integration.compiled_assembly for a compiled call in a perfect gas, else None (numpy)."""
    if compiled is not True or gas != "perfect":
        return None
    from hipex_ros.methods.kernels import numba_enabled
    if not numba_enabled():
        return None
    from hipex_ros.integration import compiled_assembly
    return compiled_assembly


def _assembled(mesh, conditions, parts, reference, gamma, gas, compiled, t_bw, name, state):
    """The AeroResult of the face sums (numpy; compiled_assembly's reference)."""
    mach = conditions.mach
    sums, max_cp, max_sin, detached_count, detached_area, cp_face, sin_face, floored = parts
    body = -sums[:, :3] / reference.area_m2
    moment = -sums[:, 3:] / (reference.area_m2 * reference.length_m)
    wind = np.matmul(body[:, None, :], t_bw)[:, 0, :]  # T_WB body = (body^T T_BW)^T
    q = conditions.dynamic_pressure_pa
    # The flow temperature rises monotonically with the local deflection (attached oblique
    # shock, then the normal shock beyond detachment), so its maximum is at the steepest face.
    # (np.clip's bits by two ufuncs, without its Python layer)
    theta_top = np.arcsin(np.minimum(np.maximum(max_sin, -1.0), 1.0))
    cone = name in CONE_METHODS  # the cone surface's flow (methods/tangent_cone.py)
    max_temperature, stagnation = condition_temperatures(conditions, mach, theta_top, gamma,
                                                         gas, compiled, cone)
    columns = {
        "altitude_m": conditions.altitude_m,
        "velocity_mps": conditions.velocity_mps,
        "mach": mach,
        "dynamic_pressure_pa": q,
        "reynolds": conditions.reynolds(reference.length_m),
        "alpha_deg": np.degrees(conditions.alpha_rad),
        "beta_deg": np.degrees(conditions.beta_rad),
        "temperature_k": conditions.temperature_k,
        "pressure_pa": conditions.pressure_pa,
        "density_kgm3": conditions.density_kgm3,
        "CX": body[:, 0], "CY": body[:, 1], "CZ": body[:, 2],
        "CD": -wind[:, 0], "CYw": wind[:, 1], "CL": -wind[:, 2],
        "Cl": moment[:, 0], "Cm": moment[:, 1], "Cn": moment[:, 2],
        "max_cp": max_cp,
        "max_temperature_k": max_temperature,
        "stagnation_temperature_k": stagnation,
        "detached_faces": detached_count,
        "detached_area_fraction": detached_area / mesh.area,
        "method": name,
    }
    columns.update(extremes.face_columns(mesh, cp_face, sin_face))
    columns["floored_faces"] = floored
    columns["shielded_faces"] = np.zeros(len(mach), dtype=np.int64)
    columns["shielded_area_fraction"] = np.zeros(len(mach))
    if state is not None:
        columns.update(zip(RAREFIED_KEYS, (state.knudsen_number, state.flow_regime)))
    scale = (q * reference.area_m2)[:, None]
    return AeroResult(columns, force_n=body * scale,
                      moment_nm=moment * scale * reference.length_m)
