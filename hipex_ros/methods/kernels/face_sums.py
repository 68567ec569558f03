"""
Compiled face sums of a block of conditions: sin(theta), the Cp law and the loads in one pass.

The integration's sums (integration/forces.py `_dense_sums`, docs/interfaces.md section 1)
without any conditions x faces array: per condition, over the faces f0..f1 of a block,

- sin theta = d . n of each face, as OpenBLAS's dgemm computes the product direction @ normals
  (z term last, fused multiply-adds: the same bits, so the same lit and leeward faces);
- the largest sin(theta) and its first face (kernels/first_max.py, numpy's argmax);
- the law of kernels/composed.py (`lit_law` on the lit faces, `dark_law` on the leeward
  ones): tangent-wedge, tangent-cone or Cp = k sin^2 theta with a detachment rule and a
  shadow law;
- the six load sums [n A, r x n A] Cp, the largest Cp and its first face (with the zero
  shadow: the largest lit Cp, or 0 at the steepest face where none is positive, as
  integration/extremes.py), the detached count and area, the floored count.

A condition with a face the numpy law must decide (within 1e-9 of sin(theta*) or 1e-12 of
nu_max, kernels/composed.py) is flagged; the caller recomputes it by the block kernel of its
law on `sin_rows`, the same sin(theta) bits (integration/fused_sums.py).  The sums are
reassociated (vectorized), so they agree with the matrix product of the block path to
rounding (test/test_fused_sums.py).
"""

import numpy as np

from hipex_ros.methods.kernels import njit
from hipex_ros.methods.kernels import composed
from hipex_ros.methods.kernels.composed import CONE, dark_law, EXPANSION, lit_law, ZERO
from hipex_ros.methods.kernels.distinct import njit_distinct
from hipex_ros.methods.kernels.first_max import first_max
from hipex_ros.methods.kernels import prandtl_meyer as pm
from hipex_ros.methods.kernels import tangent_cone as cone

#: Columns of the float outputs: the six load sums, max Cp, max sin(theta), detached area.
N_FLOAT = 9
#: Faces per chunk of `block_sums` at most: the face data (10 rows) and the workspace (15
#: rows) of 8192 faces are 1.6 MiB, within a core's L2 cache.
CHUNK = 8192
#: Conditions whose load sums share one read of the loads (`_load_sums_4`).
GROUP = 4
#: Columns of the int outputs: face of max Cp, face of max sin(theta), detached count,
#: floored count, flag (1: the caller recomputes the condition).
N_INT = 5


@njit(inline="always", error_model="numpy")
def _sin(dx, dy, dz, normals_t, i):
    """Sin theta = d . n of face i (normals_t (3, F)); contracted, dgemm's bits (z last)."""
    return dz * normals_t[2, i] + (dy * normals_t[1, i] + dx * normals_t[0, i])


@njit(error_model="numpy", fastmath={"contract"})
def _sin_row(dx, dy, dz, normals_t, f0, n_face, out):
    """out[:n_face] = d . n of the faces f0.. (normals_t (3, F)): dgemm's FMA order."""
    for f in range(n_face):
        out[f] = _sin(dx, dy, dz, normals_t, f0 + f)


@njit(error_model="numpy")
def _sin_rows(direction, normals_t, f0, f1, out):
    """Body of `sin_rows`."""
    for c in range(direction.shape[0]):
        _sin_row(direction[c, 0], direction[c, 1], direction[c, 2], normals_t, f0, f1 - f0,
                 out[c])


def sin_rows(direction: np.ndarray, normals_t: np.ndarray, f0: int, f1: int) -> np.ndarray:
    """
    (c, f1 - f0) sin(theta) of faces f0..f1 for directions (c, 3): the bits of the kernel.

    normals_t (3, F): the unit normals, C-contiguous.
    """
    out = np.empty((direction.shape[0], f1 - f0))
    _sin_rows(np.ascontiguousarray(direction), normals_t, f0, f1, out)
    return out


@njit(error_model="numpy", fastmath={"reassoc", "nsz", "contract"})
def _load_sums(cp, loads_t, f0, n_face, out):
    """out[0:6] += sum of cp[:n_face] loads_t[:, f0:f0 + n_face] (reassociated: vectorized)."""
    t0 = t1 = t2 = t3 = t4 = t5 = 0.0
    for f in range(n_face):
        value, i = cp[f], f0 + f
        t0 += value * loads_t[0, i]
        t1 += value * loads_t[1, i]
        t2 += value * loads_t[2, i]
        t3 += value * loads_t[3, i]
        t4 += value * loads_t[4, i]
        t5 += value * loads_t[5, i]
    out[0] += t0
    out[1] += t1
    out[2] += t2
    out[3] += t3
    out[4] += t4
    out[5] += t5


@njit(error_model="numpy", fastmath={"reassoc", "nsz", "contract"})
def _load_sums_4(cp, loads_t, f0, n_face, out):
    """`_load_sums` of the GROUP = 4 rows of cp (4, f) into out (4, N_FLOAT): one loads read."""
    a0 = a1 = a2 = a3 = a4 = a5 = b0 = b1 = b2 = b3 = b4 = b5 = 0.0
    c0 = c1 = c2 = c3 = c4 = c5 = d0 = d1 = d2 = d3 = d4 = d5 = 0.0
    for f in range(n_face):
        i = f0 + f
        l0, l1, l2 = loads_t[0, i], loads_t[1, i], loads_t[2, i]
        l3, l4, l5 = loads_t[3, i], loads_t[4, i], loads_t[5, i]
        p, q, r, t = cp[0, f], cp[1, f], cp[2, f], cp[3, f]
        a0 += p * l0
        a1 += p * l1
        a2 += p * l2
        a3 += p * l3
        a4 += p * l4
        a5 += p * l5
        b0 += q * l0
        b1 += q * l1
        b2 += q * l2
        b3 += q * l3
        b4 += q * l4
        b5 += q * l5
        c0 += r * l0
        c1 += r * l1
        c2 += r * l2
        c3 += r * l3
        c4 += r * l4
        c5 += r * l5
        d0 += t * l0
        d1 += t * l1
        d2 += t * l2
        d3 += t * l3
        d4 += t * l4
        d5 += t * l5
    for k, (a, b, c, d) in enumerate(((a0, b0, c0, d0), (a1, b1, c1, d1), (a2, b2, c2, d2),
                                      (a3, b3, c3, d3), (a4, b4, c4, d4), (a5, b5, c5, d5))):
        out[0, k] += a
        out[1, k] += b
        out[2, k] += c
        out[3, k] += d


@njit(error_model="numpy", fastmath={"reassoc", "nsz"})
def _detached_area(areas, f0, lit_face, lit_detached, n_lit):
    """Sum of the areas of the lit faces flagged detached (reassociated: vectorized)."""
    total = 0.0
    for j in range(n_lit):
        total += areas[f0 + lit_face[j]] * lit_detached[j]
    return total


@njit_distinct(error_model="numpy", fastmath={"contract"})  # a * b + c: one FMA
def block_sums(direction, normals_t, loads_t, areas, f0, f1, consts, impact, kind, table,
               pm_table, zero_in_shadow, fout, iout, s_row, cp_rows, lit_s, lit_face, lit_cp,
               lit_detached, dark_s, dark_face, dark_cp, work_a, work_b, work_i):
    """
    The sums of c conditions over the faces f0..f1 (module docstring), into fout and iout.

    direction (c, 3) the airspeed directions, normals_t (3, F), loads_t (6, F) the rows of
    [n A, r x n A], areas (F,); consts (c, composed.N_CONSTANTS), impact, kind, table and
    pm_table as composed.block_kernel.  Out: fout (c, N_FLOAT), iout (c, N_INT) (faces as
    mesh indices).  The faces are taken in chunks of the workspace's length (n,), cp_rows
    (GROUP, n): each chunk's face data serves all the conditions (kept in cache); the
    workspace is passed in, distinct arrays.
    """
    n_cond, chunk = direction.shape[0], s_row.shape[0]
    for c in range(n_cond):
        fout[c, :6] = 0.0
        fout[c, 6] = fout[c, 7] = -np.inf
        fout[c, 8] = 0.0
        iout[c, :] = 0
    for g0 in range(f0, f1, chunk):
        n_face = min(f1, g0 + chunk) - g0
        for c in range(n_cond):
            _condition_chunk(direction[c], consts[c], normals_t, areas, g0, n_face, impact,
                             kind, table, pm_table, zero_in_shadow, fout[c], iout[c], s_row,
                             cp_rows[c % GROUP], lit_s, lit_face, lit_cp, lit_detached,
                             dark_s, dark_face, dark_cp, work_a, work_b, work_i)
            g = c % GROUP
            if g == GROUP - 1:  # the load sums of the group's GROUP conditions
                _load_sums_4(cp_rows, loads_t, g0, n_face, fout[c - g:c + 1])
            elif c == n_cond - 1:  # the last, partial group
                for h in range(g + 1):
                    _load_sums(cp_rows[h], loads_t, g0, n_face, fout[c - g + h])
    if zero_in_shadow:
        for c in range(n_cond):  # no positive Cp: 0 at the steepest face
            if not fout[c, 6] > 0.0:
                fout[c, 6], iout[c, 0] = 0.0, iout[c, 1]


@njit(inline="always", error_model="numpy")
def _condition_chunk(d, k, normals_t, areas, g0, n_face, impact, kind, table, pm_table,
                     zero_in_shadow, out, ints, s_row, cp_row, lit_s, lit_face, lit_cp,
                     lit_detached, dark_s, dark_face, dark_cp, work_a, work_b, work_i):
    """
    One condition (direction d, constants k) on the faces g0..g0 + n_face: Cp into cp_row.

    Merges its largest sin(theta) and Cp (the earlier face on ties), detached count and
    area, floored count and flag into out (N_FLOAT,) and ints (N_INT,).
    """
    dx, dy, dz = d[0], d[1], d[2]
    cp_row[:n_face] = 0.0
    n_lit = n_dark = 0
    if kind == ZERO:
        for f in range(n_face):  # sin theta, gathered (store always, advance if lit)
            s = _sin(dx, dy, dz, normals_t, g0 + f)
            lit_s[n_lit] = s
            lit_face[n_lit] = f
            n_lit += s > 0.0
    else:
        for f in range(n_face):  # (advance if lit / leeward)
            s = _sin(dx, dy, dz, normals_t, g0 + f)
            lit_s[n_lit] = s
            lit_face[n_lit] = f
            n_lit += s > 0.0
            dark_s[n_dark] = s
            dark_face[n_dark] = f
            n_dark += s < 0.0
    if n_lit:  # the steepest face is lit: the first of the largest lit sin(theta)
        top, where = first_max(lit_s[:n_lit])
        top_face = lit_face[where]
    else:
        _sin_row(dx, dy, dz, normals_t, g0, n_face, s_row)
        top, top_face = first_max(s_row[:n_face])
    hits, edge = lit_law(k, impact, table, lit_s, n_lit, lit_cp, lit_detached)
    floored, nu_edge = dark_law(k, kind, pm_table, dark_s, n_dark, dark_cp, work_a, work_b,
                                work_i)
    for j in range(n_lit):  # scatter
        cp_row[lit_face[j]] = lit_cp[j]
    for j in range(n_dark):
        cp_row[dark_face[j]] = dark_cp[j]
    if zero_in_shadow:  # the largest lit Cp (block_sums: 0 where none is positive)
        best, where = first_max(lit_cp[:n_lit])
        best_face = lit_face[where] if n_lit else 0
    else:
        best, best_face = first_max(cp_row[:n_face])
    if best > out[6]:
        out[6], ints[0] = best, g0 + best_face
    if top > out[7]:
        out[7], ints[1] = top, g0 + top_face
    if hits:
        out[8] += _detached_area(areas, g0, lit_face, lit_detached, n_lit)
    ints[2] += hits
    ints[3] += floored
    ints[4] |= edge > 0 or nu_edge > 0


def sums(impact: str, shadow: str, direction: np.ndarray, consts: np.ndarray,
         normals_t: np.ndarray, loads_t: np.ndarray, areas: np.ndarray, f0: int, f1: int,
         zero_in_shadow: bool):
    """
    The face sums of a block (`block_sums`): (fout (c, N_FLOAT), iout (c, N_INT)).

    Parameters
    ----------
    impact, shadow : str
        The model's impact method and shadow law (its rule is in `consts`).
    direction : (c, 3) float
        Airspeed directions, body axes.
    consts : (c, composed.N_CONSTANTS) float
        composed.constants of the conditions.
    normals_t : (3, F) float
        Unit normals, C-contiguous.
    loads_t : (6, F) float
        [n A, r x n A] transposed, C-contiguous.
    areas : (F,) float
        Face areas, m^2.
    f0, f1 : int
        The block's faces.
    zero_in_shadow : bool
        The law's Cp is 0 in shadow (registry.Method).

    """
    n_cond, n_face = direction.shape[0], min(f1 - f0, CHUNK)
    gamma = float(consts[0, 12])
    code = composed.impact_code(impact)
    kind = composed.shadow_kind(shadow)
    table = cone.flat_table(gamma) if code == CONE else cone.NO_TABLE
    pm_table = pm.start_table(gamma) if kind == EXPANSION else cone.NO_TABLE
    fout = np.empty((n_cond, N_FLOAT))
    iout = np.empty((n_cond, N_INT), dtype=np.int64)
    work = [np.empty(n_face) for _ in range(8)]
    block_sums(np.ascontiguousarray(direction), normals_t, loads_t, areas, f0, f1, consts,
               code, kind, table, pm_table, bool(zero_in_shadow), fout, iout, work[0],
               np.empty((GROUP, n_face)), work[1], np.empty(n_face, dtype=np.int64),
               *work[2:5], np.empty(n_face, dtype=np.int64), *work[5:],
               np.empty(n_face, dtype=np.int64))
    return fout, iout


def wedge_sums(direction, consts, *args):
    """`sums` of tangent-wedge from its own constants (kernels/tangent_wedge.constants)."""
    full = np.zeros((consts.shape[0], composed.N_CONSTANTS))
    full[:, :consts.shape[1]] = consts
    full[:, composed.RULE + 2] = 1.0  # the newtonian rule: Cp,max sin^2 theta
    return sums("tangent-wedge", "zero", direction, full, *args)


def warm_sums(law_sums, consts):
    """Compile, or load from the disk cache, `block_sums` through a law's sums (2 faces)."""
    normals_t = np.array([[1.0, -0.6], [0.0, 0.8], [0.0, 0.0]])
    law_sums(np.array([[1.0, 0.0, 0.0], [0.6, 0.8, 0.0]]), consts, normals_t,
             np.ones((6, 2)), np.ones(2), 0, 2, True)
