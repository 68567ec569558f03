"""
The bundled example bag: a constant-dynamic-pressure climb with an angle-of-attack sweep.

A 60 kPa constant-q climb from 30 to 50 km (airspeed from the US Standard Atmosphere 1976
density, q = rho V^2 / 2), 300 `flight_state` messages at 10 Hz; alpha sweeps between -5 and
15 deg (period 10 s) and beta between -2 and 2 deg (period 15 s). Deterministic: the same
bytes on every run (scripts/make_example_bag.py writes it into hipex_ros/data/bags/).
"""

from pathlib import Path

import numpy as np

from hipex_ros.errors import BagError

#: Name of the bundled example bag (a directory under hipex_ros/data/bags/).
EXAMPLE_BAG = "constant_q_climb"
#: Parameters of the example flight.
DYNAMIC_PRESSURE_PA = 60_000.0
FROM_ALTITUDE_M = 30_000.0
TO_ALTITUDE_M = 50_000.0
MESSAGES = 300
RATE_HZ = 10.0
#: Bag time of the first message: 2026-01-01T00:00:00Z, ns.
START_NS = 1_767_225_600 * 1_000_000_000


def example_bag_path(name=EXAMPLE_BAG):
    """Return the path of a bundled bag directory; BagError if it is not installed."""
    path = Path(__file__).resolve().parent.parent / "data" / "bags" / name
    if not (path / "metadata.yaml").is_file():
        raise BagError(f"bundled bag '{name}' not found at {path} "
                       f"(build it with scripts/make_example_bag.py)")
    return path


def example_flight(messages=MESSAGES, rate_hz=RATE_HZ):
    """
    Return (bag_time_ns (n,), states (n, 4)) of the example climb.

    States are altitude_m, airspeed_mps, alpha_rad, beta_rad; airspeed holds q = 60 kPa
    (q = rho V^2 / 2 with the US76 density, via hipex_ros.trajectory.generate_trajectory).
    """
    from hipex_ros.trajectory import generate_trajectory
    trajectory = generate_trajectory("constant-q", DYNAMIC_PRESSURE_PA,
                                     from_altitude_m=FROM_ALTITUDE_M,
                                     to_altitude_m=TO_ALTITUDE_M, points=int(messages))
    period_ns = int(round(1e9 / float(rate_hz)))
    times_ns = START_NS + period_ns * np.arange(int(messages), dtype=np.int64)
    t = (times_ns - START_NS) * 1e-9
    alpha = np.radians(5.0 + 10.0 * np.sin(2.0 * np.pi * t / 10.0))
    beta = np.radians(2.0 * np.sin(2.0 * np.pi * t / 15.0))
    states = np.column_stack([trajectory["altitude_m"].to_numpy(),
                              trajectory["velocity_mps"].to_numpy(), alpha, beta])
    return times_ns, states


def write_flight_state_bag(path, times_ns, states, storage="mcap", topic="/flight_state"):
    """
    Write labelled `flight_state` messages (std_msgs/Float64MultiArray) into a new bag.

    path must not exist; storage is "mcap" or "sqlite3" (rosbag2 metadata version 9).
    Returns the bag path.
    """
    from rosbags.rosbag2 import StoragePlugin, Writer

    from hipex_ros.bag.process import encode_flight_states, jazzy_typestore, reliable_qos
    plugin = {"mcap": StoragePlugin.MCAP, "sqlite3": StoragePlugin.SQLITE3}[storage]
    raws = encode_flight_states(states)
    with Writer(Path(path), version=9, storage_plugin=plugin) as writer:
        connection = writer.add_connection(topic, "std_msgs/msg/Float64MultiArray",
                                           typestore=jazzy_typestore(),
                                           offered_qos_profiles=reliable_qos())
        for timestamp, raw in zip(np.asarray(times_ns).tolist(), raws):
            writer.write(connection, timestamp, raw)
    return Path(path)


def write_example_bag(path, storage="mcap", messages=MESSAGES, rate_hz=RATE_HZ):
    """Write the example climb (see example_flight) as a new bag at path; return the path."""
    times_ns, states = example_flight(messages, rate_hz)
    return write_flight_state_bag(path, times_ns, states, storage=storage)
