"""
Pure conversions between ROS 2 messages and the hipex_ros core (DESIGN.md section 3).

Nothing here creates a node or touches the middleware: the functions turn an input message into
the four numbers of a flight state, and the core's result into the output messages, so that they
can be tested without ROS discovery.
"""


from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, Vector3, Vector3Stamped, WrenchStamped
import numpy as np
from sensor_msgs.msg import Temperature
from std_msgs.msg import ColorRGBA, Float64MultiArray, MultiArrayDimension
from visualization_msgs.msg import Marker, MarkerArray

from hipex_ros.errors import FlightConditionError
from hipex_ros.frames import air_data_from_flu_velocity

#: Layout label of the `flight_state` input (one dimension, comma-separated field names).
FLIGHT_STATE_KEYS = ("altitude_m", "airspeed_mps", "alpha_rad", "beta_rad")

#: Fields of `aero/coefficients`, in order (DESIGN.md section 3).
COEFFICIENT_KEYS = (
    "mach", "dynamic_pressure_pa", "reynolds", "CX", "CY", "CZ", "CD", "CYw", "CL",
    "Cl", "Cm", "Cn", "max_cp", "max_temperature_k", "stagnation_temperature_k",
)
COEFFICIENT_LABEL = ",".join(COEFFICIENT_KEYS)

#: Reason used for a `flight_state` message that does not carry exactly four values.
WRONG_LENGTH = "wrong length"

#: Offset between kelvin and degrees Celsius (sensor_msgs/Temperature is in degrees Celsius).
KELVIN_OFFSET = 273.15

_DIAGNOSTIC_LEVELS = {
    "ok": DiagnosticStatus.OK, "warn": DiagnosticStatus.WARN,
    "error": DiagnosticStatus.ERROR, "stale": DiagnosticStatus.STALE,
}


def labelled_array(keys, values):
    """Return a Float64MultiArray with one dimension labelled by the comma-joined keys."""
    data = [float(v) for v in values]
    if len(data) != len(keys):
        raise ValueError(f"{len(keys)} labels for {len(data)} values")
    msg = Float64MultiArray()
    msg.layout.dim = [MultiArrayDimension(label=",".join(keys), size=len(data),
                                          stride=len(data))]
    msg.layout.data_offset = 0
    msg.data = data
    return msg


def array_labels(msg):
    """Return the field names of a labelled Float64MultiArray (empty tuple when unlabelled)."""
    if not msg.layout.dim or not msg.layout.dim[0].label:
        return ()
    return tuple(msg.layout.dim[0].label.split(","))


def flight_state_message(altitude_m, airspeed_mps, alpha_rad, beta_rad):
    """Return a labelled `flight_state` message (altitude_m, airspeed_mps, alpha_rad, beta_rad)."""
    return labelled_array(FLIGHT_STATE_KEYS, (altitude_m, airspeed_mps, alpha_rad, beta_rad))


def flight_state_from_array(msg):
    """
    Return (altitude_m, airspeed_mps, alpha_rad, beta_rad) from a `flight_state` message.

    Raises FlightConditionError("wrong length") unless the message holds exactly four values.
    The values are not checked here (hipex_ros.freestream.check_flight_states does that).
    """
    data = msg.data
    if len(data) != len(FLIGHT_STATE_KEYS):
        raise FlightConditionError(WRONG_LENGTH)
    return tuple(float(v) for v in data)


def flight_state_from_odometry(msg, origin_altitude_m=0.0):
    """
    Return (altitude_m, airspeed_mps, alpha_rad, beta_rad) from a nav_msgs/Odometry.

    Altitude is origin_altitude_m plus pose.position.z; the twist is the body-frame
    (child_frame_id, REP-103 FLU) velocity, converted by
    hipex_ros.frames.air_data_from_flu_velocity.
    """
    linear = msg.twist.twist.linear
    airspeed, alpha, beta = (float(x) for x in air_data_from_flu_velocity(
        (linear.x, linear.y, linear.z)))
    altitude = float(origin_altitude_m) + float(msg.pose.pose.position.z)
    return altitude, airspeed, alpha, beta


def frd_to_flu_tuple(v):
    """Return the REP-103 FLU components (x, -y, -z) of a body FRD vector, as floats."""
    return float(v[0]), -float(v[1]), -float(v[2])


def coefficients_message(row):
    """Return `aero/coefficients` (labelled Float64MultiArray) from a result row (dict)."""
    return labelled_array(COEFFICIENT_KEYS, (row[k] for k in COEFFICIENT_KEYS))


def vector3_stamped(stamp, frame_id, xyz):
    """Return a geometry_msgs/Vector3Stamped with the given stamp, frame and components."""
    msg = Vector3Stamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.vector = Vector3(x=float(xyz[0]), y=float(xyz[1]), z=float(xyz[2]))
    return msg


def body_coefficients_message(stamp, frame_id, row):
    """Return `aero/body_coefficients`: (CX, CY, CZ) in the body FRD frame."""
    return vector3_stamped(stamp, frame_id, (row["CX"], row["CY"], row["CZ"]))


def wind_coefficients_message(stamp, row):
    """Return `aero/wind_coefficients`: (CD, CYw, CL) in frame `wind`."""
    return vector3_stamped(stamp, "wind", (row["CD"], row["CYw"], row["CL"]))


def moment_coefficients_message(stamp, frame_id, row):
    """Return `aero/moment_coefficients`: (Cl, Cm, Cn) in the body FRD frame."""
    return vector3_stamped(stamp, frame_id, (row["Cl"], row["Cm"], row["Cn"]))


def wrench_message(stamp, frame_id, force_frd_n, moment_frd_nm):
    """Return `aero/wrench` (N, N m) in REP-103 FLU axes from body FRD force and moment."""
    msg = WrenchStamped()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    fx, fy, fz = frd_to_flu_tuple(force_frd_n)
    mx, my, mz = frd_to_flu_tuple(moment_frd_nm)
    msg.wrench.force = Vector3(x=fx, y=fy, z=fz)
    msg.wrench.torque = Vector3(x=mx, y=my, z=mz)
    return msg


def temperature_message(stamp, frame_id, temperature_k):
    """Return sensor_msgs/Temperature in degrees Celsius (the message's unit) from kelvin."""
    msg = Temperature()
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    msg.temperature = float(temperature_k) - KELVIN_OFFSET
    msg.variance = 0.0
    return msg


def cp_colors(cp):
    """Return (F, 4) RGBA in [0, 1]: a blue-to-red ramp of Cp scaled by its largest value."""
    cp = np.nan_to_num(np.asarray(cp, dtype=float), nan=0.0, posinf=0.0, neginf=0.0)
    top = float(cp.max()) if cp.size else 0.0
    t = np.clip(cp / top, 0.0, 1.0) if top > 0.0 else np.zeros_like(cp)
    rgba = np.empty((t.size, 4))
    rgba[:, 0] = np.clip(1.5 - np.abs(4.0 * t - 3.0), 0.0, 1.0)
    rgba[:, 1] = np.clip(1.5 - np.abs(4.0 * t - 2.0), 0.0, 1.0)
    rgba[:, 2] = np.clip(1.5 - np.abs(4.0 * t - 1.0), 0.0, 1.0)
    rgba[:, 3] = 1.0
    return rgba


def _surface_marker(stamp, frame_id, namespace, points, colors):
    """Return the `aero/surface` MarkerArray with the given Point and ColorRGBA lists."""
    marker = Marker()
    marker.header.stamp = stamp
    marker.header.frame_id = frame_id
    marker.ns = namespace
    marker.id = 0
    marker.type = Marker.TRIANGLE_LIST
    marker.action = Marker.ADD
    marker.pose.orientation.w = 1.0
    marker.scale.x = marker.scale.y = marker.scale.z = 1.0
    marker.color = ColorRGBA(r=1.0, g=1.0, b=1.0, a=1.0)
    marker.frame_locked = True
    marker.points = points
    marker.colors = colors
    return MarkerArray(markers=[marker])


# Probe values with distinctive bytes, searched for in the serialized template.
_PROBE_F8 = float(np.frombuffer(b"\x11\x22\x33\x44\x55\x66\x77\x3f", dtype="<f8")[0])
_PROBE_F4 = float(np.frombuffer(b"\x11\x22\x33\x3f", dtype="<f4")[0])
_PROBE_SEC, _PROBE_NSEC = 0x11223344, 0x15263748
_PROBE_COUNT = 37


def _find_once(data, pattern, what):
    """Return the offset of the only occurrence of pattern in data."""
    offset = data.find(pattern)
    if offset < 0 or data.find(pattern, offset + 1) >= 0:
        raise ValueError(f"cannot locate the {what} in the MarkerArray template")
    return offset


def _marker_layout(frame_id, namespace):
    """
    Return (bytes, byte order, stamp, points, colours, point length, colour length) of a template.

    One MarkerArray with _PROBE_COUNT corners of distinctive values is serialized by rclpy and
    the stamp, corners (24 bytes each), colours (16 bytes each) and the two sequence lengths
    are located by their byte patterns (padding bytes are not zeroed by the serializer, so the
    layout is found by content, not by comparing serializations). Raises ValueError if not found.
    """
    from rclpy.serialization import serialize_message
    n = _PROBE_COUNT
    p = Point(x=_PROBE_F8, y=_PROBE_F8, z=_PROBE_F8)
    c = ColorRGBA(r=_PROBE_F4, g=_PROBE_F4, b=_PROBE_F4, a=_PROBE_F4)
    data = serialize_message(_surface_marker(Time(sec=_PROBE_SEC, nanosec=_PROBE_NSEC),
                                             frame_id, namespace, [p] * n, [c] * n))
    if data[1] not in (0, 1):
        raise ValueError("unexpected CDR encapsulation of the MarkerArray template")
    order = "<" if data[1] == 1 else ">"          # CDR_LE / CDR_BE encapsulation
    stamp = np.array([(_PROBE_SEC, _PROBE_NSEC)],
                     dtype=[("s", order + "i4"), ("n", order + "u4")]).tobytes()
    points = np.full(3 * n, _PROBE_F8, dtype=order + "f8").tobytes()
    colours = np.full(4 * n, _PROBE_F4, dtype=order + "f4").tobytes()
    at_stamp = _find_once(data, stamp, "stamp")
    at_points = _find_once(data, points, "corners")
    at_colours = _find_once(data, colours, "colours")
    if not at_stamp < at_points < at_points + len(points) <= at_colours:
        raise ValueError("unexpected field order in the MarkerArray template")
    length = np.array([n], dtype=order + "u4").tobytes()

    def length_before(offset, lowest):
        for at in (offset - 4, offset - 8):
            if at >= lowest and data[at:at + 4] == length:
                return at
        raise ValueError("cannot locate a sequence length in the MarkerArray template")
    return (data, order, slice(at_stamp, at_stamp + 8),
            slice(at_points, at_points + len(points)),
            slice(at_colours, at_colours + len(colours)),
            length_before(at_points, at_stamp + 8),
            length_before(at_colours, at_points + len(points)))


class SurfaceMarkerBuilder:
    """
    Build the `aero/surface` MarkerArray of one mesh (TRIANGLE_LIST, one colour per face).

    Converting tens of thousands of Point and ColorRGBA objects costs rclpy microseconds each,
    so the CDR bytes are assembled with numpy instead: a small template (see _marker_layout)
    gives the fixed fields, the corners (REP-103 FLU, fixed) are written once, and each call
    writes only the stamp and the (3F, 4) float32 colours. Sequence sizes are multiples of 8
    bytes, so every later field keeps its CDR alignment whatever the number of corners.
    `build_bytes` returns what Publisher.publish accepts; `build` returns the MarkerArray
    (deserialized from the same bytes).
    """

    def __init__(self, vertices, faces, frame_id, namespace="hipex_cp"):
        """Prepare the template of a body FRD mesh (vertices (V, 3), faces (F, 3))."""
        faces = np.asarray(faces).reshape(-1, 3)
        corners = np.asarray(vertices, dtype=float)[faces.reshape(-1)]
        corners = corners * np.array([1.0, -1.0, -1.0])   # FRD -> FLU (a rotation, keeps winding)
        self.faces = int(faces.shape[0])
        self.frame_id = frame_id
        self.namespace = namespace
        zero, order, stamp, points, colours, point_len, colour_len = _marker_layout(
            frame_id, namespace)
        count = corners.shape[0]
        length = np.array([count], dtype=order + "u4").tobytes()
        parts = [zero[:point_len], length, zero[point_len + 4:points.start],
                 corners.astype(order + "f8").tobytes(),
                 zero[points.stop:colour_len], length, zero[colour_len + 4:colours.start]]
        colour_start = sum(len(part) for part in parts)
        parts += [bytes(16 * count), zero[colours.stop:]]
        self._template = bytearray(b"".join(parts))
        self._stamp = stamp
        self._colours = slice(colour_start, colour_start + 16 * count)
        self._stamp_dtype = np.dtype([("sec", order + "i4"), ("nsec", order + "u4")])
        self._colour_dtype = np.dtype(order + "f4")

    def build_bytes(self, stamp, cp):
        """Return the serialized MarkerArray for a stamp and per-face Cp (F,)."""
        colours = np.repeat(cp_colors(cp), 3, axis=0).astype(self._colour_dtype)
        buffer = self._template.copy()
        buffer[self._stamp] = np.array([(stamp.sec, stamp.nanosec)],
                                       dtype=self._stamp_dtype).tobytes()
        buffer[self._colours] = colours.tobytes()
        return bytes(buffer)

    def build(self, stamp, cp):
        """Return the MarkerArray for a stamp and per-face Cp (F,)."""
        from rclpy.serialization import deserialize_message
        return deserialize_message(self.build_bytes(stamp, cp), MarkerArray)


def key_values(mapping):
    """Return a list of diagnostic_msgs/KeyValue from a mapping (values turned into str)."""
    return [KeyValue(key=str(k), value=_to_text(v)) for k, v in mapping.items()]


def _to_text(value):
    """Return a compact text form of a diagnostic value."""
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, np.ndarray):
        return repr(value.tolist())
    return str(value)


def diagnostic_status(name, level, message, values, hardware_id=""):
    """Return a diagnostic_msgs/DiagnosticStatus; level is "ok", "warn", "error" or "stale"."""
    return DiagnosticStatus(level=_DIAGNOSTIC_LEVELS[level], name=name, message=message,
                            hardware_id=hardware_id, values=key_values(values))


def diagnostic_array(stamp, statuses):
    """Return a diagnostic_msgs/DiagnosticArray with the given stamp and statuses."""
    msg = DiagnosticArray()
    msg.header.stamp = stamp
    msg.status = list(statuses)
    return msg


def diagnostic_values(msg, name):
    """Return the key/value dict of the status called `name` in a DiagnosticArray (test aid)."""
    for status in msg.status:
        if status.name == name:
            return {kv.key: kv.value for kv in status.values}
    raise KeyError(name)


def stamp_to_seconds(stamp):
    """Return a builtin_interfaces/Time as float seconds."""
    return stamp.sec + 1e-9 * stamp.nanosec
