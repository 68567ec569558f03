"""
Compiled per-condition inputs of the viscous face kernel (numba): one call per evaluation.

The perfect-gas part of hipex_ros.viscous.loads.prepare, in the same formulas as the numpy
path (whose docstrings name the sources): the vehicle's leading point, body length,
stagnation face and nose sphere (loads.condition_geometry: the hull's extremes along the
flow, the face most normal to it, the sphere from geometry.nose_cache), the stagnation state
behind the normal shock (edge_state.stagnation_state; NACA 1135 eqs. 43, 100), the
stagnation heat-transfer coefficient of Sutton-Graves or Fay-Riddell
(loads._stagnation_conductance, stagnation), the stagnation wall of loads._stagnation_point
(wall_temperature.radiative_equilibrium), and the weak-shock constants of each Mach number
(methods.kernels.tangent_wedge.shock_constants, as oblique_shock._coefficients).  As numpy
calls on arrays of one row these cost about 0.1 ms for the live case's one condition, more
than the face kernel of a small mesh; compiled, a few microseconds.
test/test_viscous_kernel.py compares them, and the whole compiled path, with the numpy one.
"""

import math

import numpy as np

from hipex_ros.freestream.conditions import TABLE_FIELDS
from hipex_ros.methods.kernels import njit
from hipex_ros.methods.kernels.tangent_wedge import shock_constants
from hipex_ros.viscous import kernels as face
from hipex_ros.viscous.geometry import CAP_TOLERANCE
from hipex_ros.viscous.stagnation import SUTTON_GRAVES_K_AIR

#: Entries of `settings_scalars`: gamma, R, Sutherland beta and S, Prandtl, eps sigma, fixed
#: wall (NaN: radiative), 1.0 for Fay-Riddell (0.0 Sutton-Graves), stagnation passes.
N_SETTINGS = 9
#: Relative width about sin(theta_max) within which detachment is decided by asin.
_EDGE = 1.0e-9


@njit(inline="always", error_model="numpy")
def _conductance(fay_riddell, sc, rho, velocity, p_inf, p0, t0, rho_s, radius, wall):
    """Stagnation-point heat-transfer coefficient q_s / (T_0 - T_w) (perfect gas; loads)."""
    g, r_air, beta, s_k, prandtl = sc[0], sc[1], sc[2], sc[3], sc[4]
    if not fay_riddell:
        return SUTTON_GRAVES_K_AIR * math.sqrt(rho / radius) * velocity ** 3 / t0
    rho_mu_s = rho_s * (beta * t0 * math.sqrt(t0) / (t0 + s_k))
    rho_w = p0 / (r_air * wall)
    rho_mu_w = rho_w * (beta * wall * math.sqrt(wall) / (wall + s_k))
    gradient = math.sqrt(2.0 * max(p0 - p_inf, 0.0) / rho_s) / radius
    cp_gas = g * r_air / (g - 1.0)
    return (0.763 * prandtl ** -0.6 * rho_mu_s ** 0.4 * rho_mu_w ** 0.1 * math.sqrt(gradient)
            * cp_gas)


#: Rows of the freestream table (FlightConditions.rows): airspeed, Mach, temperature,
#: pressure, density.
VELOCITY, MACH, TEMPERATURE, PRESSURE, DENSITY = (TABLE_FIELDS.index(name) for name in (
    "velocity_mps", "mach", "temperature_k", "pressure_pa", "density_kgm3"))
#: Bits of condition_table's answer: a Mach number not >= 1; a stagnation face whose nose
#: sphere is not known yet (geometry.nose_sphere fits it; then call again).
SLOW, UNKNOWN_NOSE = 1, 2


@njit(error_model="numpy", fastmath={"contract"})
def _extremes(dx, dy, dz, hull_t, normals_t):
    """
    Largest and smallest d . v over the hull (3, H), and the first face of largest d . n (3, F).

    loads.condition_geometry's reductions of direction @ hull.T and direction @ normals.T
    (numpy's max, min and argmax), each product as OpenBLAS's dgemm forms it (z term last,
    fused multiply-adds: methods.kernels.driver._sin).
    """
    top, low = -np.inf, np.inf
    for i in range(hull_t.shape[1]):
        p = dz * hull_t[2, i] + (dy * hull_t[1, i] + dx * hull_t[0, i])
        top = max(top, p)
        low = min(low, p)
    best, face = -np.inf, 0
    for i in range(normals_t.shape[1]):
        s = dz * normals_t[2, i] + (dy * normals_t[1, i] + dx * normals_t[0, i])
        if s > best:
            best, face = s, i
    return top, low, face


@njit(error_model="numpy")
def condition_table(freestream, direction, hull_t, normals_t, nose, given, extent, sc, table,
                    q_s, reported, stag):
    """
    Fill table (C, kernels.N_CONDITION), q_s and reported (C,); return SLOW | UNKNOWN_NOSE bits.

    freestream (>= 8, C): FlightConditions.rows() (its rows VELOCITY, MACH, ...:
    m/s, K, Pa, kg/m^3); direction (C, 3).  The vehicle (loads.condition_geometry, whose
    compiled counterpart this is): hull_t (3, H) its hull's vertices, normals_t (3, F) its
    face normals, nose = geometry.nose_cache's (radii (F,), known (F,), centres (F, 3));
    given the nose radius of the settings (NaN: none), extent the radius without a nose.
    The stagnation faces go into stag (C,) int first; where one's sphere is not known the
    call answers UNKNOWN_NOSE and fills nothing else.  Out: the stagnation heat flux q_s,
    the reported nose radius (given, fitted, or NaN) and the table.  A row whose Mach number
    is below 1 or NaN answers SLOW (the caller refuses the call, naming the value).
    """
    radii, known, centres = nose
    n = freestream.shape[1]
    unknown = False
    for i in range(n):  # the vehicle's leading point, length and stagnation face
        top, low, first = _extremes(direction[i, 0], direction[i, 1], direction[i, 2], hull_t,
                                    normals_t)
        table[i, face.LEAD], table[i, face.LENGTH] = top, top - low
        stag[i] = first
        unknown |= not known[first]
    if unknown:
        return UNKNOWN_NOSE
    g, r_air = sc[0], sc[1]
    es, fixed, fay_riddell, passes = sc[5], sc[6], sc[7] != 0.0, int(sc[8])
    gm1, gp1 = g - 1.0, g + 1.0
    slow = 0
    for i in range(n):
        m, t_inf = freestream[MACH, i], freestream[TEMPERATURE, i]
        p_inf = freestream[PRESSURE, i]
        slow += not m >= 1.0
        fitted = radii[stag[i]]
        if given == given:
            reported[i] = r_n = given
        else:
            reported[i] = fitted
            r_n = fitted if fitted == fitted else extent
        m2 = m * m
        shock = 2.0 * g * m2 - gm1
        p0 = p_inf * ((0.5 * gp1 * m2) ** (g / gm1) * (gp1 / shock) ** (1.0 / gm1))
        t0 = t_inf * (1.0 + 0.5 * gm1 * m * m)
        rho_s = p0 / (r_air * t0)
        rho, speed = freestream[DENSITY, i], freestream[VELOCITY, i]
        if fixed == fixed:
            wall = fixed
            h_s = _conductance(fay_riddell, sc, rho, speed, p_inf, p0, t0, rho_s, r_n, wall)
        else:  # loads._stagnation_point: Sutton-Graves' H_s does not depend on the wall
            wall = 0.5 * t0
            h_s = _conductance(fay_riddell, sc, rho, speed, p_inf, p0, t0, rho_s, r_n, wall)
            for k in range(passes if fay_riddell else 1):
                if k:
                    h_s = _conductance(fay_riddell, sc, rho, speed, p_inf, p0, t0, rho_s, r_n,
                                       wall)
                wall = face._radiative(h_s, t0, es)   # wall_temperature's balance
            if fay_riddell:
                h_s = _conductance(fay_riddell, sc, rho, speed, p_inf, p0, t0, rho_s, r_n,
                                   wall)
        q_s[i] = h_s * (t0 - wall)
        m2m1, mm, b, e, t_max, _ = shock_constants(m, g)
        s_max = math.sin(t_max)
        row = table[i]
        row[face.MACH], row[face.TEMPERATURE], row[face.PRESSURE] = m, t_inf, p_inf
        row[face.CAP_TOL2] = (CAP_TOLERANCE * fitted) ** 2   # NaN: no face on a cap
        row[face.CAP_R] = fitted
        row[face.STAG_H], row[face.STAG_WALL] = h_s, wall
        row[face.STAG_T0], row[face.STAG_P0] = t0, p0
        row[face.SCALE], row[face.HALF] = b / (3.0 * math.sqrt(mm)), 0.5 * (1.0 + e)
        row[face.E] = e
        row[face.M2M1], row[face.THETA_MAX] = m2m1, t_max
        row[face.S_LO], row[face.S_HI] = s_max * (1.0 - _EDGE), s_max * (1.0 + _EDGE)
        centre = centres[stag[i]]
        row[face.CAP_X], row[face.CAP_Y], row[face.CAP_Z] = centre[0], centre[1], centre[2]
        for k in range(3):
            row[face.DX + k] = direction[i, k]
    return SLOW if slow else 0


def warm():
    """Compile `condition_table` (or load it from numba's disk cache) on no conditions."""
    empty = np.zeros(0)
    nose = (empty, np.zeros(0, dtype=np.bool_), np.zeros((0, 3)))
    condition_table(np.zeros((10, 0)), np.zeros((0, 3)), np.zeros((3, 1)), np.zeros((3, 1)),
                    nose, np.nan, 1.0, np.zeros(N_SETTINGS), np.zeros((0, face.N_CONDITION)),
                    empty, empty, np.zeros(0, dtype=np.int64))
