"""Flow temperature next to a face: the static temperature behind the local shock."""

import numpy as np

from hipex_ros.gasdynamics import normal_shock, weak_shock_angle


def stagnation_temperature(temperature_k, mach, gamma=1.4):
    """Total temperature T0 = T (1 + (gamma - 1)/2 M^2) (NACA Report 1135, eq. 43)."""
    return temperature_k * (1.0 + 0.5 * (gamma - 1.0) * mach * mach)


def flow_temperature(temperature_k, mach, theta_rad, gamma=1.4):
    """
    Static temperature behind the local shock, DESIGN.md section 1 (NACA 1135 eqs. 94, 150).

    Oblique-shock T2/T1 at the deflection theta where the shock is attached, the normal-shock
    T2/T1 at M where it is detached (theta > theta_max), the freestream T where theta <= 0.
    Arrays broadcast.
    """
    temperature_k, mach, theta = np.broadcast_arrays(
        np.asarray(temperature_k, dtype=float), np.asarray(mach, dtype=float),
        np.asarray(theta_rad, dtype=float))
    windward = theta > 0.0
    beta = weak_shock_angle(mach, np.where(windward, theta, 0.0), gamma)  # NaN: detached
    # An oblique shock's T2/T1 is the normal shock's at the normal Mach number M sin(beta);
    # a detached shock has a normal-shock part at M itself.
    normal_mach = np.where(np.isnan(beta), mach, mach * np.sin(np.nan_to_num(beta)))
    ratio = normal_shock(np.maximum(normal_mach, 1.0), gamma).T2_T1
    return temperature_k * np.where(windward, ratio, 1.0)
