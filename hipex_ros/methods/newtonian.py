"""Newtonian and modified Newtonian impact theory."""

from hipex_ros.gasdynamics import rayleigh_pitot_cp_max
from hipex_ros.methods.registry import register_method


@register_method("newtonian", "Cp = 2 sin^2(theta)")
def newtonian_cp(sin_theta, mach, gamma):
    """Newton's sine-squared law, Cp = 2 sin^2 theta (Anderson, Hypersonic and HTG, eq. 3.1)."""
    return 2.0 * sin_theta * sin_theta, None


@register_method("modified-newtonian", "Cp = Cp,max sin^2(theta), Cp,max from Rayleigh pitot")
def modified_newtonian_cp(sin_theta, mach, gamma):
    """Lees' modified Newtonian law, Cp = Cp,max sin^2 theta (Anderson, HHTGD, eq. 3.15)."""
    cp_max = rayleigh_pitot_cp_max(mach, gamma)
    return cp_max * (sin_theta * sin_theta), None
