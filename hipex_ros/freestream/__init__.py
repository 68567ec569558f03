"""Freestream: flight conditions from altitude and speed, and their validation."""

from hipex_ros.freestream.conditions import (
    check_flight_states,
    flight_conditions,
    FlightConditions,
)

__all__ = ["check_flight_states", "flight_conditions", "FlightConditions"]
