"""
Compiled face means of the plate laws over the running length (numba), in SIMD lanes.

The compiled counterpart of transition.within_face_ratios (transition.transition_ratios
and turbulent_mean.law_mean, whose docstrings give the mathematics), written so that the
loop over faces has no branch and no libm call and the compiler runs it in SIMD lanes
(methods.kernels.vector_math's log_pos and exp_neg):

- laminar, x^(-1/2): the mean over a triangle with a linear x is twice the second divided
  difference of G = (4/3) x^(3/2); with s_k = sqrt(x_k), (8/3) (s_0 s_1 + s_1 s_2 + s_0 s_2)
  / ((s_0 + s_1)(s_1 + s_2)(s_0 + s_2)) exactly (the differences of cubes and squares of the
  s_k divide out), free of cancellation;
- turbulent, g(R x) = max(log10 R x, 1)^-2.584 on the law's Re* = R x at the turbulent
  reference temperature (`_face`): the sixth-order Taylor series of g in x / x_m - 1 with
  the triangle's moments for every face (`_whole`), and the Gauss-Legendre quadrature of
  the tent's two pieces (NODES points each in s, x = m (hi / m)^s) for the faces whose
  corners spread beyond LAW_SPREAD of their mean or reach below Re* = 10, gathered
  (`_wides`); the quadrature runs with its points in the outer loop and the gathered
  pieces in the inner one (`_node_sums`), so that the lanes take pieces, not points;
- the faces that the transition line crosses (x_t strictly between the smallest and the
  largest corner) are gathered with those and split as viscous.transition does, into the
  triangle and the two halves of the quadrilateral: the laminar parts in closed form, the
  turbulent ones (one or two triangles per face, the case selected without a branch) by
  the same gathered quadrature (`_splits`).

The two paths agree to rounding (test/test_viscous_kernel.py).
"""

import math

import numpy as np

from hipex_ros.methods.kernels import njit
from hipex_ros.methods.kernels.distinct import njit_distinct
from hipex_ros.methods.kernels.vector_math import exp_neg, log_pos
from hipex_ros.viscous.reference_temperature import SCHULTZ_GRUNOW_POWER
from hipex_ros.viscous.turbulent_mean import (GAUSS_S, GAUSS_T, GAUSS_W, LAW_SPREAD,
                                              LOG_FLOOR, NODES, taylor_mean)

#: Smallest corner, relative to the largest, in the laminar closed form (0/0 at two zeros).
_TINY = 1.0e-24

_INV_LN10 = 1.0 / math.log(10.0)
_FLOOR_X = 10.0 ** LOG_FLOOR
#: turbulent_mean.taylor_mean, compiled (the same arithmetic).
_taylor_mean = njit(inline="always", error_model="numpy")(taylor_mean)


@njit(inline="always", error_model="numpy")
def _laminar(x0, x1, x2):
    """<x^(-1/2)> / x_m^(-1/2) over a triangle of corners >= 0 (module docstring)."""
    top = max(x0, max(x1, x2))
    floor = _TINY * top
    s0 = math.sqrt(max(x0, floor))
    s1 = math.sqrt(max(x1, floor))
    s2 = math.sqrt(max(x2, floor))
    mean = (x0 + x1 + x2) / 3.0
    value = ((8.0 / 3.0) * (s0 * s1 + s1 * s2 + s0 * s2)
             / ((s0 + s1) * (s1 + s2) * (s0 + s2)) * math.sqrt(mean))
    return value if mean > 0.0 else 1.0


@njit(inline="always", error_model="numpy")
def _law(reynolds):
    """turbulent_mean.law: max(log10 Re, 1)^-2.584."""
    log10_re = log_pos(max(reynolds, 1e-300)) * _INV_LN10
    return exp_neg(SCHULTZ_GRUNOW_POWER * log_pos(max(log10_re, LOG_FLOOR)))


@njit(inline="always", error_model="numpy")
def _piece_constants(lo, hi, w_lo, w_hi, unit):
    """
    turbulent_mean._piece's constants of int_lo^hi w(x) g(unit x) dx, w linear (no branch).

    (flat, span, log_m, w_m, slope, m_safe): the exact integral below x_f, ln(hi / m), log10
    Re at m, w(m), w's slope and m (1 where nothing lies above x_f: span 0).
    """
    floor_x = _FLOOR_X / unit                       # inf where unit = 0
    m = min(max(floor_x, lo), hi)
    slope = (w_hi - w_lo) / (hi - lo) if hi > lo else 0.0
    w_m = w_lo + slope * (m - lo)
    flat = 0.5 * (m - lo) * (w_lo + w_m)
    upper = hi > m
    m_safe = m if upper else 1.0
    span = log_pos(hi / m_safe if upper else 1.0)
    log_m = log_pos(unit * m_safe if upper else 10.0) * _INV_LN10
    return flat, span, log_m, w_m, slope, m_safe


@njit(inline="always", error_model="numpy")
def _store_piece(work, p, lo, hi, w_lo, w_hi, unit):
    """Column p of the pieces' table `work` (rows: flat, hi, span, log_m, w_m, slope, m, sum)."""
    flat, span, log_m, w_m, slope, m_safe = _piece_constants(lo, hi, w_lo, w_hi, unit)
    work[0, p], work[1, p], work[2, p], work[3, p] = flat, hi, span, log_m
    work[4, p], work[5, p], work[6, p], work[7, p] = w_m, slope, m_safe, 0.0


@njit_distinct(error_model="numpy")
def _node_sums(hi, span, log_m, w_m, slope, m_safe, total):
    """
    The Gauss-Legendre sums of the pieces (n,): total += W_j x_j w(x_j) g_j, x = m (hi/m)^s.

    The NODES points outside, the pieces inside: the inner loop (no branch, no libm call)
    runs in SIMD lanes; each piece's sum is taken in the order of the points, as one
    piece's loop would.
    """
    for j in range(NODES):
        t_j, s_j, w_j = GAUSS_T[j], GAUSS_S[j], GAUSS_W[j]
        for q in range(hi.shape[0]):
            x = hi[q] * exp_neg(-span[q] * t_j)
            g = exp_neg(SCHULTZ_GRUNOW_POWER
                        * log_pos(max(log_m[q] + span[q] * s_j * _INV_LN10, LOG_FLOOR)))
            total[q] += w_j * x * (w_m[q] + slope[q] * (x - m_safe[q])) * g


@njit(error_model="numpy")
def _law_means(a, b, c, unit, out, work):
    """
    turbulent_mean.law_mean of n triangles of sorted corners a <= b <= c (n,) into out (n,).

    The Taylor form where it holds (`_law_mean`), else the tent's two pieces by Gauss-Legendre
    (`_node_sums` over the 2n pieces, their constants in work (8, >= 2n)).
    """
    n = a.shape[0]
    for q in range(n):
        height = 2.0 / max(c[q] - a[q], 1e-300)
        _store_piece(work, q, a[q], b[q], 0.0, height, unit[q])
        _store_piece(work, n + q, b[q], c[q], height, 0.0, unit[q])
    k = 2 * n
    _node_sums(work[1, :k], work[2, :k], work[3, :k], work[4, :k], work[5, :k], work[6, :k],
               work[7, :k])
    for q in range(n):
        quad = ((work[0, q] + work[2, q] * work[7, q])
                + (work[0, n + q] + work[2, n + q] * work[7, n + q]))
        wide = _wide(a[q], b[q], c[q], unit[q])       # else Taylor's, or g at equal corners
        out[q] = quad if wide else _law_mean(a[q], b[q], c[q], unit[q])


@njit(inline="always", error_model="numpy")
def _law_mean(x0, x1, x2, unit):
    """
    turbulent_mean.law_mean's Taylor form of a triangle of corners >= 0: <g(unit x)>.

    g at the mean where the corners agree; `_law_means` takes the quadrature where the Taylor
    form does not hold.
    """
    a, b, c = _sorted(x0, x1, x2)
    mean = (x0 + x1 + x2) / 3.0
    at_mean = _law(unit * mean)
    inv_mean = 1.0 / max(mean, 1e-300)
    e0, e1, e2 = a * inv_mean - 1.0, b * inv_mean - 1.0, c * inv_mean - 1.0
    taylor = at_mean * _taylor_mean(e0, e1, e2, log_pos(max(unit * mean, 10.0)))
    return taylor if c > a else at_mean


@njit(inline="always", error_model="numpy")
def _wide(a, b, c, unit):
    """Whether the face's turbulent mean needs the quadrature (not the Taylor form)."""
    mean = (a + b + c) / 3.0
    return (c > a) & ((c - a > LAW_SPREAD * mean) | (unit * a < _FLOOR_X))


@njit(inline="always", error_model="numpy")
def _face(s, ratio_p, ratio_t, edge_m, centre, flow, constants):
    """
    The centroid's running length x, its edge Re_x and the turbulent law's Re*_x, 1 / cos.

    s = sin theta, the edge ratios p_e / p_inf, T_e / T_inf and M_e, centre = c . d of one
    face (scalars: no array crosses into this inlined function, whose reference counting
    would keep the caller's loop out of SIMD lanes).  Re* at the turbulent reference
    temperature T* = 0.28 T_e + 0.22 T_r + 0.5 T_w, T_w the given wall or min(stagnation
    wall, T_r) (loads.face_values, transition.reference_reynolds).  Every square root of
    max(value, 0): the same number for the values that occur (>= 0, NaN kept), and LLVM then
    knows that no root sets errno and takes the vector instruction.
    """
    g_r, inv_r, inv_beta, s_k, half_gm1, r_turb, fixed = constants
    t_inf, p_inf, _, _, _, lead, floor, stag_wall = flow
    inv_cos = 1.0 / max(math.sqrt(max(1.0 - s * s, 0.0)), 0.1)
    temperature = t_inf * ratio_t
    velocity = edge_m * math.sqrt(max(g_r * temperature, 0.0))
    rho_u_t = p_inf * ratio_p * velocity * inv_r
    x = max((lead - centre) * inv_cos, floor)
    reynolds = rho_u_t * x * inv_beta * (temperature + s_k) / (
        temperature * temperature * math.sqrt(max(temperature, 0.0)))   # Re_e at the centroid
    recovery = temperature * (1.0 + r_turb * half_gm1 * edge_m * edge_m)
    wall = fixed if fixed == fixed else min(stag_wall, recovery)
    t_star = 0.28 * temperature + 0.22 * recovery + 0.5 * wall
    star = rho_u_t * x * inv_beta * (t_star + s_k) / (
        t_star * t_star * math.sqrt(max(t_star, 0.0)))        # Re* at the centroid
    return x, reynolds, star, inv_cos


@njit(inline="always", error_model="numpy")
def _scaled(ratio, part_mean, mean):
    """Scale a laminar ratio by (part_mean / mean)^(-1/2), 0 where part_mean = 0."""
    scale = math.sqrt(mean / max(part_mean, 1e-300))
    return ratio * scale if part_mean > 0.0 else 0.0


@njit(inline="always", error_model="numpy")
def _sorted(x0, x1, x2):
    """The three values in increasing order."""
    a = min(x0, min(x1, x2))
    c = max(x0, max(x1, x2))
    return a, (x0 + x1 + x2) - a - c, c


@njit_distinct(error_model="numpy")
def _split_laminar(a, b, c, xt, lam, tri):
    """
    The laminar part of transition_ratios of split faces (n,), and their turbulent triangles.

    Sorted corners, a < xt < c.  tri (8, 2n): rows 0-2 the corners of two triangles per face
    (columns k and n + k), rows 5-7 t, u and whether x_t <= b (branch-free).
    """
    n = a.shape[0]
    for k in range(n):
        mean = (a[k] + b[k] + c[k]) / 3.0
        low = xt[k] <= b[k]
        t = ((xt[k] - a[k]) / max(b[k] - a[k], 1e-300) if low
             else (c[k] - xt[k]) / max(c[k] - b[k], 1e-300))
        u = (xt[k] - a[k]) / (c[k] - a[k]) if low else (c[k] - xt[k]) / (c[k] - a[k])
        other = c[k] if low else a[k]
        lone = _scaled(_laminar(a[k], xt[k], xt[k]), (a[k] + 2.0 * xt[k]) / 3.0, mean)
        first = (xt[k] + b[k] + other) / 3.0
        second = (2.0 * xt[k] + other) / 3.0
        quad = ((1.0 - t) * _scaled(_laminar(xt[k], b[k], other), first, mean)
                + t * (1.0 - u) * _scaled(_laminar(xt[k], other, xt[k]), second, mean))
        lam[k] = t * u * lone if low else quad
        # turbulent: (x_t, b, other) and (x_t, other, x_t) where low, else (c, x_t, x_t)
        p0, p1, p2 = _sorted(xt[k], b[k] if low else c[k], other if low else xt[k])
        q0, q1, q2 = _sorted(xt[k], other if low else c[k], xt[k])
        tri[0, k], tri[1, k], tri[2, k] = p0, p1, p2
        tri[0, n + k], tri[1, n + k], tri[2, n + k] = q0, q1, q2
        tri[5, k], tri[6, k], tri[7, k] = t, u, 1.0 if low else 0.0


@njit(error_model="numpy")
def _splits(a, b, c, xt, unit, law_c, lam, turb, tri, work):
    """transition_ratios of the gathered split faces (n,) into lam, turb (transition.py)."""
    n = a.shape[0]
    _split_laminar(a, b, c, xt, lam, tri)
    for k in range(n):
        tri[3, k] = tri[3, n + k] = unit[k]
    k2 = 2 * n
    _law_means(tri[0, :k2], tri[1, :k2], tri[2, :k2], tri[3, :k2], tri[4, :k2], work)
    for k in range(n):
        t, u, inv_law = tri[5, k], tri[6, k], 1.0 / law_c[k]
        first, second = tri[4, k], tri[4, n + k]
        turb[k] = ((1.0 - t) * first * inv_law + t * (1.0 - u) * second * inv_law
                   if tri[7, k] != 0.0 else t * u * (first * inv_law))


@njit_distinct(error_model="numpy")
def _lengths(srow, pe, te, me, cx, cy, cz, k0x, k0y, k0z, k1x, k1y, k1z, k2x, k2y, k2z,
             flow, constants, re_tr, a_, b_, c_, xt_, unit_, law_):
    """
    Per face (n,): its smallest, middle and largest corner, x_t, R and g(Re*_c) (vectorized).

    The transition length, the turbulent law's Reynolds number per metre R = Re*_c / x_c
    and the law g(Re*_c) at the centroid; each output its own array (distinct: no run-time
    overlap check keeps the loop from SIMD lanes); the corners' coordinates (n,) each.
    """
    dx, dy, dz, lead = flow[2], flow[3], flow[4], flow[5]
    for q in range(srow.shape[0]):
        x, reynolds, star, inv_cos = _face(srow[q], pe[q], te[q], me[q],
                                           dx * cx[q] + dy * cy[q] + dz * cz[q], flow,
                                           constants)
        x0 = max((lead - (dx * k0x[q] + dy * k0y[q] + dz * k0z[q])) * inv_cos, 0.0)
        x1 = max((lead - (dx * k1x[q] + dy * k1y[q] + dz * k1z[q])) * inv_cos, 0.0)
        x2 = max((lead - (dx * k2x[q] + dy * k2y[q] + dz * k2z[q])) * inv_cos, 0.0)
        a_[q], b_[q], c_[q] = _sorted(x0, x1, x2)
        xt_[q] = re_tr * x / reynolds if reynolds > 0.0 else np.inf
        unit_[q] = star / x
        law_[q] = _law(star)


@njit_distinct(error_model="numpy")
def _whole(a, b, c, xt, unit, law_c, lam, turb):
    """The whole-face means of both laws, each kept where it holds, Taylor's (vectorized)."""
    for q in range(a.shape[0]):
        laminar = xt[q] >= c[q]
        turbulent = xt[q] <= a[q]
        whole_lam = _laminar(a[q], b[q], c[q])       # both computed, selected: no branch
        whole_turb = _law_mean(a[q], b[q], c[q], unit[q]) / law_c[q]
        whole_turb = whole_turb if c[q] > 0.0 else 1.0      # all corners 0
        lam[q] = whole_lam if laminar else 0.0
        turb[q] = whole_turb if turbulent and not laminar else 0.0


@njit(error_model="numpy")
def _wides(a, b, c, unit, law_c, turb, work):
    """The turbulent quadrature mean of the gathered faces (n,) over g(Re*_c)."""
    _law_means(a, b, c, unit, turb, work)
    for k in range(a.shape[0]):
        turb[k] = turb[k] / law_c[k]


@njit(error_model="numpy")
def running_length_ratios(srow, pe, te, me, cx, cy, cz, corners, f0, flow, sc, lam, turb,
                          scratch, index, tri, work):
    """
    transition.within_face_ratios of one condition's faces into lam, turb (n,) (module doc).

    corners (9, F): the corners' x, y, z in turn, the n faces from column f0; flow: (T_inf,
    p_inf, d_x, d_y, d_z, lead, floor, stagnation wall) of the condition; sc the kernels'
    scalars (gamma, R, Sutherland beta, S, r_lam, r_turb, c_h, Re_tr, eps sigma, fixed wall);
    scratch (20, >= n), tri (8, >= 2n) and work (8, >= 4n) float, index (2, >= n) int.  The
    running length as kernels._boundary_layer's.  Every array C-contiguous and its rows taken
    as rows (scratch[j, :n]): numba then knows their layout, and the loops over faces run in
    SIMD lanes.  Scratch rows: 0-5 each face's a, b, c, x_t, R, g(Re*_c); 6-13 the split
    faces' (the same six, then lam and turb), 14-19 the wide ones' (a, b, c, R, g, turb),
    gathered by their indices (index rows 0 and 1: one store per face).
    """
    n = srow.shape[0]
    constants = (sc[0] * sc[1], 1.0 / sc[1], 1.0 / sc[2], sc[3], 0.5 * (sc[0] - 1.0), sc[5],
                 sc[9])
    end = f0 + n
    _lengths(srow, pe, te, me, cx, cy, cz, corners[0, f0:end], corners[1, f0:end],
             corners[2, f0:end], corners[3, f0:end], corners[4, f0:end], corners[5, f0:end],
             corners[6, f0:end], corners[7, f0:end], corners[8, f0:end], flow, constants, sc[7],
             scratch[0, :n], scratch[1, :n], scratch[2, :n], scratch[3, :n], scratch[4, :n],
             scratch[5, :n])
    _whole(scratch[0, :n], scratch[1, :n], scratch[2, :n], scratch[3, :n], scratch[4, :n],
           scratch[5, :n], lam, turb)
    s, m = _choose(scratch[0, :n], scratch[1, :n], scratch[2, :n], scratch[3, :n],
                   scratch[4, :n], index[0], index[1])
    split, wide = index[0, :s], index[1, :m]
    for j in range(6):  # gather the split faces' six, and the wide faces' five (no x_t)
        _gather(scratch[j], split, scratch[6 + j])
    for j, row in enumerate((0, 1, 2, 4, 5)):
        _gather(scratch[row], wide, scratch[14 + j])
    _splits(scratch[6, :s], scratch[7, :s], scratch[8, :s], scratch[9, :s], scratch[10, :s],
            scratch[11, :s], scratch[12, :s], scratch[13, :s], tri, work)
    _wides(scratch[14, :m], scratch[15, :m], scratch[16, :m], scratch[17, :m],
           scratch[18, :m], scratch[19, :m], work)
    for k in range(s):  # scatter
        q = split[k]
        lam[q] = scratch[12, k]
        turb[q] = scratch[13, k]
    for k in range(m):
        turb[wide[k]] = scratch[19, k]


@njit(error_model="numpy")
def _choose(a, b, c, xt, unit, split, wide):
    """
    Gather the split and the wide faces' indices into split, wide (n,) int; their counts.

    Split: the transition line crosses the face (x_t strictly within its corners); wide: a
    turbulent face whose corners spread too far for the Taylor series (`_wide`).  Each face
    is stored in both, the count advanced where it is chosen.
    """
    n_split = n_wide = 0
    for q in range(a.shape[0]):
        low, top, xt_q = a[q], c[q], xt[q]
        wide[n_wide] = q
        n_wide += (xt_q <= low) & (xt_q < top) & _wide(low, b[q], top, unit[q])
        split[n_split] = q
        n_split += (xt_q > low) & (xt_q < top)
    return n_split, n_wide


@njit_distinct(error_model="numpy")
def _gather(source, chosen, out):
    """out[k] = source[chosen[k]] for the k of chosen (distinct arrays: SIMD gathers)."""
    for k in range(chosen.shape[0]):
        out[k] = source[chosen[k]]
