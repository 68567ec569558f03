"""Flight conditions: freestream state from altitude and airspeed (or Mach), and input checks."""

from dataclasses import dataclass, fields

import numpy as np
from numpy.typing import ArrayLike

from hipex_ros.atmosphere import ALTITUDE_MAX_M, ALTITUDE_MIN_M, us76
from hipex_ros.errors import FlightConditionError

#: Largest |alpha| and |beta| accepted, rad: the full circle. (alpha, beta) and
#: (alpha +- pi, +-pi - beta) are the same airspeed direction in body axes with wind axes
#: turned by pi about x (lift and side force change sign with them): both are evaluated as
#: given (docs/interfaces.md, "Angles").
ANGLE_MAX_RAD = np.pi

#: Largest airspeed evaluated, m/s: a sanity bound on the input, not a bound of validity.
#: It lies above every Earth entry flown (Apollo 11.0 km/s, Stardust 12.9 km/s at entry
#: interface, NASA SP-2000-4029) and above the HipeX paper's own 95 760 Pa corridor at 50 km
#: (13.7 km/s, Mach 41), and keeps every result finite. Far below it the calorically perfect
#: gas of the shock relations already overstates flow temperatures (above about 2 500 K:
#: README, "Limits of the model"); those results are reproducible, not physical.
AIRSPEED_MAX_MPS = 20000.0

#: Largest non-dimensional body rate |omega| L_ref / V accepted.  The local-inclination
#: picture with rates (integration/rates.py) takes each face's Cp from the freestream Mach
#: number rescaled to the face's own speed; it is a quasi-steady approximation that holds while
#: the rotation adds a small part of the flight speed at the body's extremities.  At 0.5 a point
#: one L_ref from the moment reference moves at half the flight speed: beyond it the local
#: Mach number of a receding face can fall below 1 and the impact picture (an attached
#: hypersonic layer at the local inclination) fails.  Flight values are far smaller
#: (|q| L / 2V of order 0.01 in pitch oscillations of entry capsules, AGARD-AR-302).
RATE_HAT_MAX = 0.5

#: Rejection reasons of `check_flight_states`, in the order they are tested (new ones are
#: appended, never inserted).
REASONS = ("non-finite", "altitude out of range", "negative airspeed", "subsonic",
           "alpha out of range", "beta out of range", "airspeed out of range",
           "rates out of range")
_REASON_TEXT = np.array(("",) + REASONS)


def rate_norm(rates_radps: np.ndarray) -> np.ndarray:
    """|omega| of (..., 3) body rates, rad/s: numpy.linalg.norm's 2-norm on the last axis."""
    # (norm's own sum for real arrays, sqrt(add.reduce(x * x)), without its Python checks:
    # the same bits, so that flight_conditions and check_flight_states decide alike)
    return np.sqrt(np.add.reduce(rates_radps * rates_radps, axis=-1))


def check_flight_states(altitude_m: ArrayLike, airspeed_mps: ArrayLike, alpha_rad: ArrayLike,
                        beta_rad: ArrayLike,
                        speed_of_sound_mps: "ArrayLike | None" = None,
                        rates_radps: "ArrayLike | None" = None,
                        length_m: "float | None" = None) -> np.ndarray:
    """
    Reason each flight state cannot be evaluated ("" where it can), docs/interfaces.md section 4.

    Rejected: NaN or infinite values, an altitude outside the US76 range, negative airspeed,
    airspeed below Mach 1, |alpha| or |beta| above 180 deg, airspeed above
    `AIRSPEED_MAX_MPS`, body rates with |omega| L / V above `RATE_HAT_MAX` (NaN rates are
    "non-finite").  Returns an array of str.
    `speed_of_sound_mps`, when the caller has it already, saves the atmosphere look-up.

    Parameters
    ----------
    altitude_m : (...) float
        Geometric altitude, m.
    airspeed_mps : (...) float
        Airspeed, m/s.
    alpha_rad : (...) float
        Angle of attack, rad.
    beta_rad : (...) float
        Sideslip angle, rad.
    speed_of_sound_mps : (...) float or None
        US76 speed of sound at `altitude_m`, m/s, if known; None: looked up.
    rates_radps : (..., 3) float or None
        Body rates p, q, r, rad/s (body FRD); None: zero.
    length_m : float or None
        Reference length L of the rate check, m; needed with `rates_radps`.

    Returns
    -------
    reasons : (...) str
        The first reason of `REASONS` that rejects each state, "" where it is accepted; the
        broadcast shape of the inputs.

    """
    columns = [np.asarray(x, dtype=float)
               for x in (altitude_m, airspeed_mps, alpha_rad, beta_rad)]
    if rates_radps is not None:  # (..., 3): its leading shape broadcasts with the others
        w = np.asarray(rates_radps, dtype=float)
        columns.append(np.empty(w.shape[:-1]))
    h, v, a, b = np.broadcast_arrays(*columns)[:4]
    code = np.zeros(h.shape, dtype=np.int8)  # 0: accepted, k: REASONS[k - 1], first one wins

    def mark(mask, k):
        code[(code == 0) & mask] = k

    with np.errstate(invalid="ignore"):
        mark(~(np.isfinite(h) & np.isfinite(v) & np.isfinite(a) & np.isfinite(b)), 1)
        mark(~((h >= ALTITUDE_MIN_M) & (h <= ALTITUDE_MAX_M)), 2)
        mark(v < 0.0, 3)
        ok = code == 0
        if ok.any():
            sound = np.full(h.shape, np.nan)
            if speed_of_sound_mps is None:
                sound[ok] = us76(h[ok]).speed_of_sound_mps
            else:
                sound[ok] = np.broadcast_to(speed_of_sound_mps, h.shape)[ok]
            mark(ok & (v < sound), 4)
        mark(np.abs(a) > ANGLE_MAX_RAD, 5)
        mark(np.abs(b) > ANGLE_MAX_RAD, 6)
        mark(v > AIRSPEED_MAX_MPS, 7)
        if rates_radps is not None:
            w = np.broadcast_to(w, h.shape + (3,))
            mark(~np.isfinite(w).all(axis=-1), 1)
            if length_m is None:
                raise FlightConditionError("check_flight_states: rates need length_m")
            mark(rate_norm(w) * float(length_m) > RATE_HAT_MAX * v, 8)
    return _REASON_TEXT[code]


@dataclass(frozen=True, eq=False)
class FlightConditions:
    """A batch of C flight conditions: 1-D arrays of length C, SI units, angles in radians."""

    altitude_m: np.ndarray
    velocity_mps: np.ndarray
    mach: np.ndarray
    alpha_rad: np.ndarray
    beta_rad: np.ndarray
    temperature_k: np.ndarray
    pressure_pa: np.ndarray
    density_kgm3: np.ndarray
    viscosity_pas: np.ndarray
    speed_of_sound_mps: np.ndarray
    rates_radps: "np.ndarray | None" = None
    #: Not a field: the (10, C) float table whose rows are the fields altitude_m ...
    #: speed_of_sound_mps in field order, where one holds them (methods.kernels.freestream
    #: sets it; a subset or a copy has none), so that a compiled step takes one array.
    table = None

    def __post_init__(self):
        """Zero body rates (C, 3) when none are given."""
        if self.rates_radps is None:
            object.__setattr__(self, "rates_radps", np.zeros((len(self), 3)))

    def __len__(self):
        """Number of conditions."""
        return int(self.altitude_m.shape[0])

    def __getitem__(self, index):
        """Subset (index, slice or boolean mask), always 1-D."""
        values = {f.name: np.atleast_1d(getattr(self, f.name)[index]) for f in fields(self)}
        values["rates_radps"] = values["rates_radps"].reshape(-1, 3)
        return FlightConditions(**values)

    def rows(self) -> np.ndarray:
        """
        The fields altitude_m ... speed_of_sound_mps as the rows of one (10, C) float array.

        `table` where the conditions hold one, else a new array (field order: TABLE_FIELDS).
        """
        if self.table is not None:
            return self.table
        return np.array([getattr(self, name) for name in TABLE_FIELDS], dtype=np.float64)

    @property
    def has_rates(self) -> bool:
        """Whether any condition carries a non-zero body rate."""
        return bool(np.any(self.rates_radps))

    @property
    def dynamic_pressure_pa(self):
        """Dynamic pressure q = rho V^2 / 2, Pa."""
        return 0.5 * self.density_kgm3 * self.velocity_mps ** 2

    def reynolds(self, length_m: ArrayLike) -> np.ndarray:
        """
        Reynolds number Re = rho V L / mu on the length `length_m`.

        Parameters
        ----------
        length_m : float or (C,) float
            Reference length L, m.

        Returns
        -------
        reynolds : (C,) float
            Freestream Reynolds number of each condition.

        """
        return self.density_kgm3 * self.velocity_mps * length_m / self.viscosity_pas


def flight_conditions(altitude_m: ArrayLike, *, velocity_mps: "ArrayLike | None" = None,
                      mach: "ArrayLike | None" = None, alpha_rad: ArrayLike = 0.0,
                      beta_rad: ArrayLike = 0.0, rates_radps: "ArrayLike | None" = None,
                      length_m: "float | None" = None) -> FlightConditions:
    """
    Freestream of the US Standard Atmosphere 1976 at geometric altitude, broadcast to 1-D.

    Give exactly one of `velocity_mps` and `mach` (Mach on the US76 speed of sound).  Raises
    `FlightConditionError` (or `AtmosphereRangeError`) naming the first bad condition.

    Parameters
    ----------
    altitude_m : (...) float
        Geometric altitude, m.
    velocity_mps : (...) float or None
        Airspeed, m/s.
    mach : (...) float or None
        Freestream Mach number.
    alpha_rad : (...) float
        Angle of attack, rad.
    beta_rad : (...) float
        Sideslip angle, rad.
    rates_radps : (3,) or (..., 3) float or None
        Body rates p, q, r about the moment reference, rad/s, body FRD; None: zero.
    length_m : float or None
        Reference length of the rate check (|omega| L / V <= RATE_HAT_MAX); None: rates
        are only checked to be finite.

    Returns
    -------
    FlightConditions
        C conditions, C the size of the inputs' broadcast shape; every field (C,) float but
        `rates_radps` (C, 3).

    Raises
    ------
    FlightConditionError
        For both or neither of `velocity_mps` and `mach`, or a rejected condition (see
        `check_flight_states`).
    AtmosphereRangeError
        For an altitude outside the US76 range.

    """
    if (velocity_mps is None) == (mach is None):
        raise FlightConditionError("give exactly one of velocity_mps and mach")
    speed = velocity_mps if mach is None else mach
    columns = (altitude_m, speed, alpha_rad, beta_rad)
    if not all(x.__class__ is np.ndarray and x.ndim == 1 and x.shape == altitude_m.shape
               for x in columns):   # (equal 1-D arrays, the live case, need no broadcast)
        columns = np.broadcast_arrays(*columns)
    # one float copy of the four (4, C), its rows the columns
    h, speed, alpha, beta = np.array(columns, dtype=float).reshape(4, -1)
    finite = np.isfinite(h)
    # (np.count_nonzero: a whole-array test without the Python layer of ndarray.all/any,
    # which costs more than the arithmetic of one condition)
    if np.count_nonzero(finite) != h.size:
        raise FlightConditionError(f"altitude is not finite: {h[~finite][0]:g}")
    atm = us76(h)   # (its fields are (C,) float arrays, as h)
    a = atm.speed_of_sound_mps
    velocity = speed if mach is None else speed * a
    # The checks of check_flight_states, in one expression for the common all-good case
    # (NaN fails every comparison); check_flight_states names the reasons otherwise.
    good = np.isfinite(velocity) & (velocity >= a) & (velocity <= AIRSPEED_MAX_MPS) \
        & (np.abs(alpha) <= ANGLE_MAX_RAD) & (np.abs(beta) <= ANGLE_MAX_RAD)
    rates = None
    if rates_radps is not None:
        rates = np.asarray(rates_radps, dtype=float)
        rates = np.array(rates if rates.shape == h.shape + (3,) else
                         np.broadcast_to(rates, h.shape + (3,)))
    spinning = rates is not None and np.count_nonzero(rates) > 0
    if spinning:  # the rate checks of check_flight_states, as one expression too
        with np.errstate(invalid="ignore"):
            norm = rate_norm(rates)   # (NaN or inf where a rate is not finite)
            good &= np.isfinite(norm) & ~(
                norm * (0.0 if length_m is None else float(length_m)) > RATE_HAT_MAX * velocity)
    if np.count_nonzero(good) != good.size:
        reason = check_flight_states(h, velocity, alpha, beta, speed_of_sound_mps=a,
                                     rates_radps=rates if spinning else None,
                                     length_m=0.0 if length_m is None else length_m)
        bad = np.flatnonzero(reason != "")
        if bad.size:
            i = bad[0]
            raise FlightConditionError(
                f"flight condition {i} rejected ({reason[i]}): altitude {h[i]:g} m, "
                f"airspeed {velocity[i]:g} m/s, alpha {alpha[i]:g} rad, beta {beta[i]:g} rad"
                + (f", rates {', '.join(f'{x:g}' for x in rates[i])} rad/s" if spinning else "")
                + (f" (the limit is {AIRSPEED_MAX_MPS:g} m/s)"
                   if reason[i] == "airspeed out of range" else "")
                + (f" (|omega| L / V at most {RATE_HAT_MAX:g})"
                   if reason[i] == "rates out of range" else "")
                + (f" ({bad.size} bad conditions in all)" if bad.size > 1 else ""))
    return FlightConditions(
        altitude_m=h, velocity_mps=velocity, mach=velocity / a, alpha_rad=alpha, beta_rad=beta,
        temperature_k=atm.temperature_k, pressure_pa=atm.pressure_pa,
        density_kgm3=atm.density_kgm3, viscosity_pas=atm.viscosity_pas,
        speed_of_sound_mps=a, rates_radps=rates)


#: The FlightConditions fields that are the rows of its `table` (`FlightConditions.rows`).
TABLE_FIELDS = tuple(f.name for f in fields(FlightConditions))[:10]
