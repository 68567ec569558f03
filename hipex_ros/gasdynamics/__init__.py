"""Shock relations of a calorically perfect gas: normal shock, weak oblique shock, detachment."""

from hipex_ros.gasdynamics.normal_shock import NormalShock, normal_shock, rayleigh_pitot_cp_max
from hipex_ros.gasdynamics.oblique_shock import (deflection_angle, oblique_pressure_ratio,
                                                 oblique_shock_weak, ObliqueShock,
                                                 shock_temperature_ratio, theta_max,
                                                 weak_shock_angle)

__all__ = ["NormalShock", "ObliqueShock", "deflection_angle", "normal_shock",
           "oblique_pressure_ratio", "oblique_shock_weak", "rayleigh_pitot_cp_max",
           "shock_temperature_ratio", "theta_max", "weak_shock_angle"]
