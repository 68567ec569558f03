"""
When and how viscous_sums runs the compiled per-face kernel (hipex_ros.viscous.kernels).

As the compiled Cp laws (hipex_ros.methods.kernels): only where numba is installed and
HIPEX_NUMBA is not 0, and then by the call alone, never by what ran before in the process:
`compiled` True (a configured AeroModel: the node, `hipex bag`), or None and at least
LOAD_ELEMENTS conditions x faces; the numpy path otherwise, and always for a gas model other
than "perfect" (equilibrium air solves its shocks iteratively, hipex_ros.viscous.equilibrium).
The two paths agree to rounding (test/test_viscous_kernel.py).
"""

import functools
import threading
from typing import Optional

import numpy as np

from hipex_ros.atmosphere.sutherland import SUTHERLAND_BETA, SUTHERLAND_S_K
from hipex_ros.gasdynamics.normal_shock import check_mach_gamma
from hipex_ros.gasdynamics.oblique_shock import theta_max
from hipex_ros.methods.kernels import numba_enabled
from hipex_ros.viscous import geometry
from hipex_ros.viscous.reference_temperature import R_AIR
from hipex_ros.viscous.wall_temperature import STAGNATION_PASSES, STEFAN_BOLTZMANN

#: An evaluation of this many conditions x faces (about 0.15 s on the numpy path) uses the
#: kernel when the call leaves it open (compiled None).
LOAD_ELEMENTS = 1 << 19
#: Conditions x faces per block of the kernel: at least this many (under a millisecond, so
#: that evaluate's worker threads share even one condition on a mesh of 16 k faces) ...
BLOCK_ELEMENTS = 1 << 13
#: ... and at least 1/BLOCKS_PER_EVALUATION of the evaluation, up to the numpy path's block
#: size (the Python work around a block, about 0.1 ms, then stays below 2 % of the kernel's).
BLOCKS_PER_EVALUATION = 8


def block_elements(elements: int, largest: int) -> int:
    """Conditions x faces per block of an evaluation of `elements` (numpy path's: largest)."""
    return min(largest, max(BLOCK_ELEMENTS, elements // BLOCKS_PER_EVALUATION))


#: No faces within 1e-9 of sin(theta_max) (the common case of face_block's band lists).
_NO_FACES = np.zeros(0, dtype=np.int64)
_NO_DECISIONS = np.zeros(0, dtype=np.bool_)

_LOCK = threading.Lock()
_MODULE = []


def _load():
    """Import hipex_ros.viscous.kernels and compile (or load) its kernel, once."""
    with _LOCK:
        if not _MODULE:
            from hipex_ros.viscous import kernels, stagnation_kernel
            kernels.warm()
            stagnation_kernel.warm()
            _MODULE.extend((kernels, stagnation_kernel))
    return _MODULE[0]


def kernel_module(settings, elements: int, compiled: Optional[bool]):
    """hipex_ros.viscous.kernels to use for this call, or None (the numpy path)."""
    if settings.gas != "perfect" or compiled is False or not numba_enabled():
        return None
    if compiled or elements >= LOAD_ELEMENTS:
        return _MODULE[0] if _MODULE else _load()
    return None


def warm(settings) -> None:
    """Load the kernel now if `settings` (a configured model's) would use it."""
    if settings is not None:
        kernel_module(settings, 0, True)


@functools.lru_cache(maxsize=64)
def _scalars(settings, gamma):
    """The settings arrays of condition_table and face_block (ViscousSettings is frozen)."""
    fixed = (np.nan if settings.wall_temperature_k is None
             else float(settings.wall_temperature_k))
    base = [gamma, R_AIR, SUTHERLAND_BETA, SUTHERLAND_S_K]
    condition = np.array(base + [settings.prandtl, settings.emissivity * STEFAN_BOLTZMANN,
                                 fixed, float(settings.heating == "fay-riddell"),
                                 STAGNATION_PASSES])
    face = np.array(base + [float(np.sqrt(settings.prandtl)), float(np.cbrt(settings.prandtl)),
                            settings.prandtl ** (-2.0 / 3.0) * gamma * R_AIR / (gamma - 1.0),
                            settings.transition_reynolds,
                            settings.emissivity * STEFAN_BOLTZMANN, fixed])
    condition.flags.writeable = face.flags.writeable = False
    return condition, face


def block_function(kernels, mesh, conditions, direction, settings, gamma, face_geometry):
    """
    Return the compiled counterpart of viscous_sums's numpy block, q_s (C,) and R_n (C,).

    block(bounds) -> (rows, force, moment, max flux, max wall temperature) of that block of
    conditions x faces (loads._numpy_block), the same values to rounding; the per-condition
    table comes from viscous.stagnation_kernel.condition_table, with the vehicle's geometry
    of loads.condition_geometry; R_n is its nose_radius_m.
    """
    stagnation_kernel = _MODULE[1]
    vehicle = settings.vehicle if settings.vehicle is not None else mesh
    hull_t = vehicle.cached("hull_t", lambda: np.ascontiguousarray(geometry.hull_of(vehicle).T))
    normals_t = vehicle.cached("viscous_normals_t",
                               lambda: np.ascontiguousarray(vehicle.normals.T))
    given = np.nan if settings.nose_radius_m is None else float(settings.nose_radius_m)
    n_cond = direction.shape[0]
    table = np.empty((n_cond, kernels.N_CONDITION))
    q_s, reported = np.empty(n_cond), np.empty(n_cond)
    stag = np.empty(n_cond, dtype=np.int64)
    condition_scalars, scalars = _scalars(settings, gamma)
    arguments = (conditions.rows(), direction, hull_t, normals_t,
                 geometry.nose_cache(vehicle), given, geometry.largest_extent(vehicle),
                 condition_scalars, table, q_s, reported, stag)
    answer = stagnation_kernel.condition_table(*arguments)
    if answer & stagnation_kernel.UNKNOWN_NOSE:   # fit the new stagnation faces' spheres
        geometry.nose_sphere(vehicle, stag)
        answer = stagnation_kernel.condition_table(*arguments)
    if answer & stagnation_kernel.SLOW:  # raises FlightConditionError naming the value
        check_mach_gamma(np.asarray(conditions.mach, dtype=float), gamma)
    key = ("viscous_faces", id(face_geometry))
    block_faces = mesh._cache.get(key)
    if block_faces is None:  # per block of faces: (26, f), one contiguous row per quantity
        faces_ = np.vstack(
            [mesh.centroids.T, np.einsum("ij,ij->i", mesh.centroids, mesh.centroids)[None],
             mesh.areas[None]] + [f.T for f in face_geometry]
            + [mesh.vertices[mesh.faces[:, k]].T for k in range(3)] + [mesh.normals.T])
        block_faces = mesh._cache[key] = {"all": faces_}

    def block(bounds):
        rows, faces = bounds
        part = block_faces.get((faces.start, faces.stop))
        if part is None:  # the block's columns, contiguous (a race only copies twice)
            part = block_faces[faces.start, faces.stop] = np.ascontiguousarray(
                block_faces["all"][:, faces])
        sin_t = direction[rows] @ mesh.normals[faces].T   # (the kernel clips it, as face_values)
        out = np.empty((sin_t.shape[0], kernels.N_OUT))
        cond = table[rows]
        if kernels.face_block(cond, sin_t, part, scalars, _NO_FACES, _NO_FACES, _NO_DECISIONS,
                              out):  # faces within 1e-9 of sin(theta_max): numpy's arcsin decides
            band_rows, band_cols = np.nonzero((sin_t >= cond[:, kernels.S_LO, None])
                                              & (sin_t <= cond[:, kernels.S_HI, None]))
            attached = (np.arcsin(sin_t[band_rows, band_cols])
                        <= theta_max(conditions.mach[rows][band_rows], gamma)[0])  # edge_state
            kernels.face_block(cond, sin_t, part, scalars, band_rows, band_cols, attached, out)
        return rows, out[:, 0:3], out[:, 3:6], out[:, 6], out[:, 7]

    return block, q_s, reported
