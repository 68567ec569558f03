"""
Compiled per-face viscous arithmetic (numba): friction weights and heating of a block.

The perfect-gas body of hipex_ros.viscous.loads.face_values, element by element in the same
formulas as the numpy path (whose docstrings name the sources): the tangent-wedge edge state
(the weak root of Thompson's cubic, gasdynamics.oblique_shock._weak_root; NACA 1135 eqs.
128-132; the modified Newtonian state beyond detachment, edge_state), the running length
(geometry), the transition test, the nose region and Lees' distribution (stagnation), the
recovery and reference temperatures and the flat plate (reference_temperature), and the
radiative-equilibrium wall (wall_temperature).  The loops over faces are branch-free and use
only +, *, /, sqrt and selects, so that the compiler runs them in SIMD lanes:

- the weak root is the tangent-wedge kernel's (methods.kernels.tangent_wedge.weak_w2: W^2
  with one division and two roots, cos(acos(x)/3) by a polynomial polished by Newton);
- log10, the Schultz-Grunow power and the isentrope's power come from log_pos and exp_neg,
  Lees' angle phi = acos(sin theta) from atan2_pos (methods.kernels.vector_math);
- both branches of every choice (laminar or turbulent, attached or detached, nose or plate)
  are computed and one is selected;
- faces within 1e-9 of sin(theta_max) are counted; where there are any the caller runs the
  block again with numpy's arcsin decision for them (hipex_ros.viscous.compiled), so that
  attached or detached is the numpy path's bit for bit.

Per condition the kernel sums the friction force and moment from the weights w = tau /
cos theta and w sin theta of each face (loads.weight_sums' products, reassociated so that
they vectorize) and takes the largest heat flux and wall temperature.  The two paths agree
to rounding (test/test_viscous_kernel.py).

Import only where numba is installed (hipex_ros.methods.kernels.numba_enabled); `load` does.
"""

import math

import numpy as np

from hipex_ros.methods.kernels import njit
from hipex_ros.methods.kernels.distinct import njit_distinct
from hipex_ros.methods.kernels.tangent_wedge import weak_w2
from hipex_ros.methods.kernels.vector_math import atan2_pos, exp_neg, log_pos
from hipex_ros.viscous.face_means_kernel import running_length_ratios
from hipex_ros.viscous.stagnation import G_SERIES, SERIES_PHI
from hipex_ros.viscous.wall_temperature import NEWTON_STEPS, OUTER_PASSES, TINY_SLOPE

_INV_LN10 = 1.0 / math.log(10.0)
#: Columns of the per-condition table (viscous.stagnation_kernel.condition_table).
(MACH, TEMPERATURE, PRESSURE, LEAD, LENGTH, CAP_TOL2, STAG_H, STAG_WALL, STAG_T0, STAG_P0,
 SCALE, HALF, E, M2M1, THETA_MAX, S_LO, S_HI, CAP_X, CAP_Y, CAP_Z, CAP_R, DX, DY, DZ) = range(24)
N_CONDITION = 24
#: Entries of `scalars`: gamma, R, Sutherland beta and S, recovery factors laminar and
#: turbulent, c_h = Pr^(-2/3) gamma R / (gamma - 1), transition Re, eps sigma, the fixed
#: wall temperature (NaN: radiative equilibrium).
N_SCALARS = 10
#: Faces per chunk of `face_block`: its scratch arrays and the chunk's inputs stay in a
#: core's L2 cache.
CHUNK = 2048
#: Columns of the output of `face_block`: force (3), moment (3), max flux, max wall, the
#: count of faces within 1e-9 of sin(theta_max).
N_OUT = 9


@njit(inline="always", error_model="numpy")
def _attached(s, k):
    """
    p_e/p_inf, T_e/T_inf and M_e behind the weak shock at sin theta = s (edge_state).

    k: the condition's constants (`_edge_constants`).  s <= 0 (leeward) is the Mach wave:
    ratios 1 and M_e = M to rounding, as the numpy path.
    """
    m, g, scale, half, e, m2m1, s_hi, four_m2, k_p, gm1, gp1, cp_term, p_scale, t0_t, expo = k
    n2, v4 = weak_w2(min(max(s, 0.0), s_hi), scale, half, e)   # W^2 = n2 / v4
    mn2 = four_m2 * v4 / (n2 * m2m1 + 4.0 * v4)
    ratio_p = (mn2 - 1.0) * k_p + 1.0
    t2 = gm1 * mn2 + 2.0
    mach2 = (2.0 * g) * mn2 - gm1
    numerator = gp1 * gp1 * m * m * mn2 - 4.0 * (mn2 - 1.0) * (g * mn2 + 1.0)
    return (ratio_p, t2 * ratio_p / (gp1 * mn2),
            math.sqrt(max(numerator / (mach2 * t2), 0.0)))


@njit(inline="always", error_model="numpy")
def _edge(s, attached, k):
    """`_attached`, or where not `attached` the modified Newtonian state (edge_state)."""
    att_p, att_t, att_m = _attached(s, k)
    cp_term, p_scale, t0_t, expo, gm1 = k[11], k[12], k[13], k[14], k[9]
    det_p = 1.0 + cp_term * (s * s)
    det_t = t0_t * exp_neg(log_pos(det_p * p_scale) * expo)
    det_m = math.sqrt(max(2.0 / gm1 * (t0_t / det_t - 1.0), 0.0))
    if attached:
        return att_p, att_t, att_m
    return det_p, det_t, det_m


@njit(inline="always", error_model="numpy")
def _edge_constants(cond, g):
    """The constants of `_edge` from one row of the condition table."""
    m, t_inf, p_inf = cond[MACH], cond[TEMPERATURE], cond[PRESSURE]
    t0, p0 = cond[STAG_T0], cond[STAG_P0]
    gm1, gp1 = g - 1.0, g + 1.0
    cp_max = 2.0 * (p0 / p_inf - 1.0) / (g * m * m)
    return (m, g, cond[SCALE], cond[HALF], cond[E], cond[M2M1], cond[S_HI], 4.0 * m * m,
            2.0 * g / gp1, gm1, gp1, 0.5 * g * m * m * cp_max, p_inf / p0, t0 / t_inf,
            gm1 / g)


@njit(inline="always", error_model="numpy")
def _g_series(k, phi):
    """stagnation._g_series of one angle."""
    y = (k * phi) * (k * phi)
    total = 0.0
    for q in range(len(G_SERIES) - 1, -1, -1):  # unrolled (constant trip count)
        total = total * y + G_SERIES[q]
    return 2.0 / (k * k) * y * y * total


@njit(inline="always", error_model="numpy")
def _lees(phi, sin_p, cos_p, inv):
    """
    Lees' q/q_s (stagnation.lees_distribution), both forms of D computed, one selected.

    inv = 1 / (gamma M^2).
    """
    sin2 = 2.0 * sin_p * cos_p
    one_minus_cos2 = 2.0 * sin_p * sin_p
    sin4 = 2.0 * sin2 * (1.0 - one_minus_cos2)
    one_minus_cos4 = 2.0 * sin2 * sin2
    p2 = phi * phi
    closed = ((1.0 - inv) * (p2 - 0.5 * phi * sin4 + 0.125 * one_minus_cos4)
              + 4.0 * inv * (p2 - phi * sin2 + 0.5 * one_minus_cos2))
    series = (1.0 - inv) * _g_series(4.0, phi) + 4.0 * inv * _g_series(2.0, phi)
    d = series if phi < SERIES_PHI else closed
    ratio = 2.0 * phi * sin_p * ((1.0 - inv) * cos_p * cos_p + inv) / math.sqrt(d)
    ratio = min(max(ratio, 0.0), 1.0)
    return 1.0 if phi < 1e-3 else ratio


@njit(inline="always", error_model="numpy")
def _plates(base_lam, base_turb, rho_u_t, re_t, velocity, wall, s_k, c_h):
    """
    Shear and H of reference_temperature.plate_at_wall, laminar and turbulent (4 values).

    Each law at its own T* (base_lam or base_turb + wall / 2), with fewer divisions: rho* u =
    rho_u_t / T*, rho_u_t = p u / R, and Re* = rho* u x / mu* = re_t (T* + S) / (T*^2
    sqrt(T*)), re_t = p u x / (R beta).
    """
    t_lam = base_lam + 0.5 * wall
    t_turb = base_turb + 0.5 * wall
    re_lam = max(re_t * (t_lam + s_k) / (t_lam * t_lam * math.sqrt(t_lam)), 1.0e-30)
    re_turb = max(re_t * (t_turb + s_k) / (t_turb * t_turb * math.sqrt(t_turb)), 1.0e-30)
    half_lam = 0.664 / math.sqrt(re_lam) * 0.5 * (rho_u_t / t_lam)
    log_re = max(log_pos(re_turb) * _INV_LN10, 1.0)
    half_turb = 0.370 * exp_neg(log_pos(log_re) * -2.584) * 0.5 * (rho_u_t / t_turb)
    return half_lam * velocity, half_lam * c_h, half_turb * velocity, half_turb * c_h


@njit(inline="always", error_model="numpy")
def _radiative(h, t_d, es):
    """wall_temperature.radiative_equilibrium of one face (NEWTON_STEPS steps, unrolled)."""
    t = min(t_d, math.sqrt(math.sqrt(h * t_d / es)))
    for _ in range(NEWTON_STEPS):
        t3 = t * t * t
        num = (t - t_d) * h + es * t3 * t
        t = t - num / max(t3 * (4.0 * es) + h, TINY_SLOPE)
    return min(max(t, 0.0), t_d)


@njit_distinct(error_model="numpy", fastmath={"contract"})
def _boundary_layer(srow, pe, te, me, cx, cy, cz, nose_, nose_h_, flux_, wall_, w_, ws_, cond,
                    sc):
    """
    The boundary layer of one condition's faces: wall, heat flux and friction weights.

    Reads sin theta, the edge ratios pe, te, me, the centroids, the nose flags and Lees'
    conductances (n,), and in flux_ and wall_ the laminar and turbulent parts of the face
    means of the plate laws (transition.within_face_ratios, face_means_kernel); writes the
    flux, the wall temperature and the weights w, w sin theta (n,).  Compiled with the
    array arguments marked distinct (methods.kernels.distinct), so that the loop runs in
    SIMD lanes without run-time overlap checks.
    """
    g, r_air, beta_s, s_k = sc[0], sc[1], sc[2], sc[3]
    r_lam, r_turb, c_h, es, fixed = sc[4], sc[5], sc[6], sc[8], sc[9]
    given = fixed == fixed  # a wall temperature (NaN: radiative equilibrium)
    gm1 = g - 1.0
    n = srow.shape[0]
    t_inf, p_inf = cond[TEMPERATURE], cond[PRESSURE]
    dx, dy, dz = cond[DX], cond[DY], cond[DZ]
    lead, floor = cond[LEAD], 1.0e-3 * cond[LENGTH]
    stag_wall, t0 = cond[STAG_WALL], cond[STAG_T0]
    for q in range(n):  # everything else (vectorized)
        s = srow[q]
        cos_t = math.sqrt(1.0 - s * s)
        temperature = t_inf * te[q]
        edge_m = me[q]
        velocity = edge_m * math.sqrt(g * r_air * temperature)
        rho_u_t = p_inf * pe[q] * velocity / r_air
        x = max((lead - (dx * cx[q] + dy * cy[q] + dz * cz[q])) / max(cos_t, 0.1), floor)
        re_t = rho_u_t * x / beta_s
        part_lam = flux_[q]   # the face-mean parts (face_means_kernel)
        part_turb = wall_[q]
        mostly_turbulent = part_turb > part_lam
        kinetic = 0.5 * gm1 * edge_m * edge_m
        recovery_lam = temperature * (1.0 + r_lam * kinetic)
        recovery_turb = temperature * (1.0 + r_turb * kinetic)
        base_lam = 0.28 * temperature + 0.22 * recovery_lam
        base_turb = 0.28 * temperature + 0.22 * recovery_turb
        nose = nose_[q] != 0.0
        nose_h = nose_h_[q]
        # a given wall temperature, or OUTER_PASSES of (coefficients at the wall) ->
        # radiative-equilibrium wall (computed either way: no branch in the loop)
        wall = fixed if given else min(stag_wall, recovery_turb if mostly_turbulent
                                       else recovery_lam)
        for _ in range(OUTER_PASSES):
            _, h_lam, _, h_turb = _plates(base_lam, base_turb, rho_u_t, re_t, velocity, wall,
                                          s_k, c_h)
            h_lam *= part_lam
            h_turb *= part_turb
            h = h_lam + h_turb
            share = h_turb / h if h > 0.0 else (1.0 if mostly_turbulent else 0.0)
            drive = recovery_lam + (recovery_turb - recovery_lam) * share
            radiative = _radiative(nose_h if nose else h, t0 if nose else drive, es)
            wall = fixed if given else radiative
        shear_lam, h_lam, shear_turb, h_turb = _plates(base_lam, base_turb, rho_u_t, re_t,
                                                       velocity, wall, s_k, c_h)
        shear = shear_lam * part_lam + shear_turb * part_turb
        h_lam *= part_lam
        h_turb *= part_turb
        h = h_lam + h_turb
        share = h_turb / h if h > 0.0 else (1.0 if mostly_turbulent else 0.0)
        drive = recovery_lam + (recovery_turb - recovery_lam) * share
        flux_[q] = (nose_h * (t0 - wall)) if nose else h * (drive - wall)
        wall_[q] = wall
        w = shear / max(cos_t, 1e-9) if cos_t > 1e-9 else 0.0
        w_[q] = w
        ws_[q] = w * s


@njit(error_model="numpy", fastmath={"contract"})
def face_block(table, sin_theta, faces, sc, band_rows, band_cols, band_attached, out):
    """
    Friction force and moment and heating maxima of conditions x faces (module docstring).

    table (c, N_CONDITION); sin_theta (c, f) the numpy path's matrix product (so that both
    carry the same rounding into Lees' ratio), clipped here to [-1, 1] in place; faces (26, f), the
    block's faces by row: centroid x, y, z, |c|^2, A, n A (3), (c - r_ref) A (3),
    (c - r_ref) x n A (3), the corners (9: x, y, z of each in turn), the normal (3) (each
    row contiguous: the loops index them by position only, so that the compiler vectorizes
    them);
    sc (N_SCALARS,).  A face within 1e-9 of sin(theta_max) is taken as attached, unless
    listed in band_rows, band_cols (k,) int (row-major order) with band_attached (k,) bool:
    the numpy path's decision, which the caller supplies (compiled.block_function) when
    out's last column counts such faces.  out (c, N_OUT): the friction force (3) and moment
    (3) (loads.weight_sums' parts negated: the shear acts along -t), the largest heat flux
    and wall temperature (NaN propagates, as np.max), the count of faces within 1e-9 of
    sin(theta_max).  Returns that count over the block.
    """
    g = sc[0]
    n_all = sin_theta.shape[1]
    size = min(n_all, CHUNK)
    pe_, te_, me_ = np.empty(size), np.empty(size), np.empty(size)
    flux_, wall_, w_, ws_ = np.empty(size), np.empty(size), np.empty(size), np.empty(size)
    nose_, nose_h_, nose_s = np.empty(size), np.empty(size), np.empty(size)
    nose_list = np.empty(size, dtype=np.int64)
    split_ = np.empty((20, size))
    index_ = np.empty((2, size), dtype=np.int64)
    tri_, quad_ = np.empty((8, 2 * size)), np.empty((8, 4 * size))
    sums = np.empty(10)
    totals = np.empty(10)
    band = band_faces = 0
    for i in range(table.shape[0]):
        cond = table[i]
        s_lo, s_hi = cond[S_LO], cond[S_HI]
        k = _edge_constants(cond, g)
        flow = (cond[TEMPERATURE], cond[PRESSURE], cond[DX], cond[DY], cond[DZ], cond[LEAD],
                1.0e-3 * cond[LENGTH], cond[STAG_WALL])
        m = cond[MACH]
        cap_x, cap_y, cap_z = cond[CAP_X], cond[CAP_Y], cond[CAP_Z]
        cap_tol2, cap_r, stag_h = cond[CAP_TOL2], cond[CAP_R], cond[STAG_H]
        inv = 1.0 / (g * m * m)
        while band < band_rows.shape[0] and band_rows[band] < i:
            band += 1
        edges = 0
        totals[:] = 0.0
        max_q = max_t = -np.inf
        for f0 in range(0, n_all, size):  # chunks of faces that stay in a core's L2
            f1 = min(n_all, f0 + size)
            n = f1 - f0
            srow = sin_theta[i, f0:f1]
            cx, cy, cz = faces[0, f0:f1], faces[1, f0:f1], faces[2, f0:f1]
            nx, ny, nz = faces[23, f0:f1], faces[24, f0:f1], faces[25, f0:f1]
            pe, te, me = pe_[:n], te_[:n], me_[:n]
            beyond = 0
            for q in range(n):  # the nose cap, geometry.cap_faces (vectorized); s clipped
                s = min(max(srow[q], -1.0), 1.0)
                srow[q] = s
                beyond += s > s_hi
                edges += (s >= s_lo) & (s <= s_hi)
                gx = (cx[q] - cap_x) - cap_r * nx[q]
                gy = (cy[q] - cap_y) - cap_r * ny[q]
                gz = (cz[q] - cap_z) - cap_r * nz[q]
                nose_[q] = 1.0 if (s > 0.0) & (gx * gx + gy * gy + gz * gz <= cap_tol2) else 0.0
            if beyond == 0:  # no face beyond detachment: the weak shock alone (vectorized)
                for q in range(n):
                    pe[q], te[q], me[q] = _attached(srow[q], k)
            else:
                for q in range(n):  # both states, one selected (vectorized)
                    s = srow[q]
                    pe[q], te[q], me[q] = _edge(s, s <= s_hi, k)
            while (band < band_rows.shape[0] and band_rows[band] == i
                   and band_cols[band] < f1):  # numpy's decisions
                q = band_cols[band] - f0
                pe[q], te[q], me[q] = _edge(srow[q], band_attached[band], k)
                band += 1
            n_nose = 0
            for q in range(n):  # gather the nose faces (store always, advance on a nose one)
                nose_list[n_nose] = q
                nose_s[n_nose] = srow[q]
                n_nose += nose_[q] != 0.0
                nose_h_[q] = 0.0
            for u in range(n_nose):  # Lees' distribution on the nose faces (vectorized)
                s = nose_s[u]
                cos_t = math.sqrt(1.0 - s * s)
                nose_s[u] = _lees(atan2_pos(cos_t, s), cos_t, s, inv) * stag_h
            for u in range(n_nose):  # scatter
                nose_h_[nose_list[u]] = nose_s[u]
            running_length_ratios(srow, pe, te, me, cx, cy, cz, faces[14:23], f0, flow, sc,
                                  flux_[:n], wall_[:n], split_, index_, tri_, quad_)
            _boundary_layer(srow, pe, te, me, cx, cy, cz, nose_[:n], nose_h_[:n], flux_[:n],
                            wall_[:n], w_[:n], ws_[:n], cond, sc)
            _weighted_sums(w_[:n], ws_[:n], faces[4:14], f0, sums)
            for j in range(10):
                totals[j] += sums[j]
            max_q = _nan_max(max_q, np.max(flux_[:n]))
            max_t = _nan_max(max_t, np.max(wall_[:n]))
        dx, dy, dz = cond[DX], cond[DY], cond[DZ]
        row = out[i]
        # the friction, along -t: force sum(w s n A) - d sum(w A); moment sum(w s r x n A)
        # - (sum w r A) x d (loads.weight_sums' parts, negated)
        row[0], row[1], row[2] = (totals[1] - dx * totals[0], totals[2] - dy * totals[0],
                                  totals[3] - dz * totals[0])
        row[3] = totals[7] - (totals[5] * dz - totals[6] * dy)
        row[4] = totals[8] - (totals[6] * dx - totals[4] * dz)
        row[5] = totals[9] - (totals[4] * dy - totals[5] * dx)
        row[6] = max_q
        row[7] = max_t
        row[8] = edges
        band_faces += edges
    return band_faces


@njit(inline="always", error_model="numpy")
def _nan_max(a, b):
    """The larger of a and b, NaN if either is (as np.max)."""
    return a if a != a or a >= b else b


@njit(error_model="numpy", fastmath={"reassoc", "nsz"})
def _weighted_sums(w, ws, weights, f0, sums):
    """
    Sums w A, ws n A (3), w r A (3), ws r x n A (3) of a block (reassociated: vectorized).

    weights (10, F) C-contiguous, the n = len(w) faces from column f0; the ten sums in one
    pass over the faces.
    """
    s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = s8 = s9 = 0.0
    k0, k1, k2, k3, k4 = weights[0], weights[1], weights[2], weights[3], weights[4]
    k5, k6, k7, k8, k9 = weights[5], weights[6], weights[7], weights[8], weights[9]
    for q in range(w.shape[0]):
        a, b, i = w[q], ws[q], f0 + q
        s0 += a * k0[i]
        s1 += b * k1[i]
        s2 += b * k2[i]
        s3 += b * k3[i]
        s4 += a * k4[i]
        s5 += a * k5[i]
        s6 += a * k6[i]
        s7 += b * k7[i]
        s8 += b * k8[i]
        s9 += b * k9[i]
    sums[0], sums[1], sums[2], sums[3], sums[4] = s0, s1, s2, s3, s4
    sums[5], sums[6], sums[7], sums[8], sums[9] = s5, s6, s7, s8, s9


def warm():
    """Compile `face_block` (or load it from numba's disk cache) on an empty block."""
    none = np.zeros(0, dtype=np.int64)
    face_block(np.zeros((0, N_CONDITION)), np.zeros((0, 1)), np.zeros((26, 1)),
               np.zeros(N_SCALARS), none, none, np.zeros(0, dtype=np.bool_),
               np.zeros((0, N_OUT)))
