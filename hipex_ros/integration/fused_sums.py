"""
The face sums of a law with a compiled sums kernel: blocks with no conditions x faces array.

integration/forces.py `_dense_sums` forms sin(theta) = direction @ normals, Cp and Cp @ loads
as (c, f) arrays per block; a law whose FusedLaw has `sums` (methods/kernels/face_sums.py)
computes the same sums per condition in registers instead (docs/architecture.md).  The
blocks span FACE_CHUNK faces and as many conditions as make SUM_ELEMENTS elements (with
few conditions, more faces); they run on the
evaluation pool and are merged in face order, so that ties keep the first face as
integration/extremes.py.  A condition the kernel flags (a face the numpy law decides)
is recomputed on the block path of its law: its sin(theta) rows (`face_sums.sin_rows`, the
kernel's bits), the law's block kernel, extremes.row_max and max_cp_faces, Cp @ loads.
"""

import threading
import weakref

import numpy as np

from hipex_ros.integration import extremes

#: Faces per block where the conditions are many (the kernel takes a block's faces in
#: chunks of 8192 itself, kernels/face_sums.py CHUNK, so that they stay in a core's L2).
FACE_CHUNK = 8192
#: Conditions x faces per block (about 1 ms of work): the per-block Python cost stays small.
SUM_ELEMENTS = 1 << 18
#: Blocks at least where there are enough conditions (load balance on the pool's threads).
MIN_BLOCKS = 16
#: The fused sums are used where the law has them (False: the block path; benchmarks).
ENABLED = True

_TRANSPOSED = {}
_LOCK = threading.Lock()


def transposed_loads(loads: np.ndarray) -> np.ndarray:
    """(6, F) C-contiguous transpose of the (F, 6) loads, kept while `loads` lives."""
    with _LOCK:
        entry = _TRANSPOSED.get(id(loads))
        if entry is not None and entry[0]() is loads:
            return entry[1]
        if len(_TRANSPOSED) > 8:
            _TRANSPOSED.clear()
        value = np.ascontiguousarray(loads.T)
        _TRANSPOSED[id(loads)] = (weakref.ref(loads), value)
        return value


def _blocks(n_cond, n_face, block_elements):
    """(c0, c1, f0, f1) of the blocks, face ranges outermost (the merge order)."""
    if n_cond * n_face <= SUM_ELEMENTS and n_face <= block_elements:
        return [(0, n_cond, 0, n_face)]  # (the live case: one call, no pool)
    # many conditions: FACE_CHUNK faces (their data serves every condition of the block from
    # cache); few: more faces per block, so that a block is about SUM_ELEMENTS elements
    face_step = min(n_face, max(1024, block_elements), max(FACE_CHUNK, SUM_ELEMENTS // n_cond))
    face_step = -(-n_face // -(-n_face // face_step))  # equal face blocks
    n_ranges = -(-n_face // face_step)
    cond_step = max(1, min(SUM_ELEMENTS // face_step, n_cond * n_ranges // MIN_BLOCKS))
    return [(c0, min(n_cond, c0 + cond_step), f0, min(n_face, f0 + face_step))
            for f0 in range(0, n_face, face_step) for c0 in range(0, n_cond, cond_step)]


def _recompute(fused, direction, consts, zero_in_shadow, loads, normals_t, areas, f0, f1,
               fout, iout):
    """The flagged rows of a block's fout, iout by the law's block kernel (module docstring)."""
    from hipex_ros.methods.kernels.face_sums import sin_rows
    rows = np.flatnonzero(iout[:, 4])
    sin_theta = sin_rows(direction[rows], normals_t, f0, f1)
    cp, count, area, *floored = fused.block(sin_theta, consts[rows], areas[f0:f1])
    top, top_face = extremes.row_max(sin_theta, f0)
    top_cp, cp_face = extremes.max_cp_faces(cp, f0, None, top_face, zero_in_shadow)
    fout[rows, :6] = cp @ loads[f0:f1]
    fout[rows, 6], fout[rows, 7], fout[rows, 8] = top_cp, top, area
    iout[rows, 0], iout[rows, 1], iout[rows, 2] = cp_face, top_face, count
    iout[rows, 3] = floored[0] if floored else 0


def dense_sums(fused, direction, consts, zero_in_shadow, loads, normals_t, areas,
               block_elements, pool_map):
    """
    The outputs of forces._dense_sums by the law's compiled sums (`fused.sums`).

    direction (C, 3), consts (C, K) the law's constants, loads (F, 6), normals_t (3, F),
    areas (F,); pool_map: the evaluation pool's map.  Returns the sums
    (C, 6), max Cp, max sin(theta) (C,), detached count and area (C,), faces of max Cp and of
    max sin(theta) (C,), floored count (C,).
    """
    n_cond, n_face = direction.shape[0], normals_t.shape[1]
    loads_t = transposed_loads(loads)
    blocks = _blocks(n_cond, n_face, block_elements)

    def block(bounds):
        c0, c1, f0, f1 = bounds
        fout, iout = fused.sums(direction[c0:c1], consts[c0:c1], normals_t, loads_t, areas,
                                f0, f1, zero_in_shadow)
        if iout[:, 4].any():
            _recompute(fused, direction[c0:c1], consts[c0:c1], zero_in_shadow, loads,
                       normals_t, areas, f0, f1, fout, iout)
        return bounds, fout, iout

    if len(blocks) == 1:
        _, fout, iout = block(blocks[0])
        return _columns(fout, iout[:, [2, 0, 1, 3]])
    fout = np.zeros((n_cond, 9))
    fout[:, 6:8] = -np.inf
    iout = np.zeros((n_cond, 4), dtype=np.int64)
    for (c0, c1, _, _), part, ipart in pool_map(block, blocks):
        out, ints = fout[c0:c1], iout[c0:c1]
        out[:, :6] += part[:, :6]
        extremes.merge_max(out[:, 6], ints[:, 0], part[:, 6], ipart[:, 0])
        extremes.merge_max(out[:, 7], ints[:, 1], part[:, 7], ipart[:, 1])
        out[:, 8] += part[:, 8]
        ints[:, 2:4] += ipart[:, 2:4]
    if zero_in_shadow:  # no positive Cp on any face: 0 at the steepest face of all
        dark = ~(fout[:, 6] > 0.0)
        iout[dark, 0] = iout[dark, 1]
    return _columns(fout, iout[:, [2, 0, 1, 3]])


def _columns(fout, iout):
    """
    The outputs of dense_sums as contiguous columns.

    fout (C, 9) as kernels/face_sums.py; iout (C, 4): detached count, faces of max Cp and
    of max sin(theta), floored count.
    """
    fout = fout.T.copy()
    sums = np.ascontiguousarray(fout[:6].T)
    count, cp_face, sin_face, floored = iout.T.copy()
    return sums, fout[6], fout[7], count, fout[8], cp_face, sin_face, floored
