"""The closed-form pouring solution of Dorogovtsev & Mendes, with the paper's slips corrected.

This module is an ORACLE for the event-driven engine: it is written straight from the paper
("How sandpiles spill", cond-mat/9905052, eqs. (3)-(13)) and docs/model.md §4, and it imports
nothing else from ``thickflow_events`` (only ``fractions``, ``math`` and ``numbers`` of the
standard library).

Setup: the domain is x <= 0 with a wall at x = 0, the floor is empty and flat (h = r = 0 at
t = 0), and a constant inflow r(0, t) = r0 is kept from t = 0 on. With
``k = v_u / (v + v_u)``, ``lambda = (v + v_u) r0 / (v_u theta_f)``,
``tau = (v + v_u)^2 r0 / (v v_u^2 theta_f)`` and ``V_m = m v + (m + 1) v_u``:

- event times (eq. 7): ``t_{2m-1} = (m/2)(v+v_u)((m-1)v+(m+1)v_u) r0/(v v_u^2 theta_f)``,
  ``t_{2m} = (m(m+1)/2) tau``; the formula for t_{2m-1} gives t_{-1} = t_0 = 0 at m = 0;
- at t_{2m-1} (m >= 1) the front, at x = -m lambda (eq. 8), emits an uphill break
  x = v_u (t - t_{2m}) that reaches the wall at t_{2m}; the wall then emits a downhill break
  x = -v (t - t_{2m}) that reaches the front at t_{2m+1};
- on t_{2m-1} <= t < t_{2m+1} the front is on segment m of eq. (6),
  ``x = -(m(m+1)/2)(v+v_u)^2 r0/(v_u V_m theta_f) - (v v_u / V_m) t`` (segment 0 is the
  regime-A front x = -v t of eq. (3), where r jumps to 0);
- the profiles are eqs. (9) and (10) with the region bounds made explicit (see ``r`` and ``h``).

Exactness: ints and Fractions in give Fractions out, exactly (zeros are derived from the
inputs); any float among the parameters turns every parameter into a float and the results are
floats. Only the long-time functions (``*_asymptotic``) take square roots: they always return
floats.

Slips in the paper
------------------
The code and its documents do not copy these (docs/model.md §4); see ``SLIPS_IN_THE_PAPER``:

1. The text gives ``v_d = v_u / (v + 2 v_u)`` for t_1 < t < t_3. The front speed there is
   ``v_d = v v_u / (v + 2 v_u)``, which is eq. (6) with m = 1 (see ``PouringSolution.v_d``).
2. The caption of Fig. 2 swaps the two families. Uphill breaks follow ``x = v_u (t - t_{2m})``,
   downhill breaks ``x = -v (t - t_{2m})`` (see ``uphill_break_x`` / ``downhill_break_x``).
3. At long times the front is at ``x ~ -sqrt(2 v r0 t / theta_f)``: negative, not positive.
4. The claim that the equations also hold for an axisymmetric 3-D pile ignores the geometric
   factor of radial spreading; it is not a feature of this model.

Two further slips found while writing this module (``FURTHER_SLIPS_IN_THE_PAPER``): eqs. (4) and
(5) put the front at t_1 at ``-(v+v_u) r0/(v v_u theta_f)`` (that is -t_1, a time) instead of
``-lambda = -(v+v_u) r0/(v_u theta_f)``; and the second argument of h in eq. (10) is printed as
``0`` where ``t`` is meant.

>>> from fractions import Fraction as F
>>> s = PouringSolution(v=F(3, 10), v_u=1, theta_f=1, r0=1)
>>> s.k, s.layer_width, s.time_scale
(Fraction(10, 13), Fraction(13, 10), Fraction(169, 30))
>>> [s.event_time(n) for n in range(5)]
[Fraction(0, 1), Fraction(13, 3), Fraction(169, 30), Fraction(143, 10), Fraction(169, 10)]
>>> s.front(s.event_time(3)) == -2 * s.layer_width
True
"""

from __future__ import annotations

import math
import numbers
from fractions import Fraction
from typing import Any, Union

# The number types of ``thickflow_events.numbers``, written here again: this module imports nothing
# from the package.
Number = Union[int, float, Fraction, numbers.Rational]
Value = Any

__all__ = ["PouringSolution", "SLIPS_IN_THE_PAPER", "FURTHER_SLIPS_IN_THE_PAPER"]

SLIPS_IN_THE_PAPER = [
    "v_d: the paper gives v_d = v_u/(v + 2 v_u) for t_1 < t < t_3; the correct front speed is "
    "v_d = v v_u/(v + 2 v_u), eq. (6) with m = 1.",
    "Fig. 2 caption swaps the two families: uphill breaks (of r and h) follow x = v_u (t - t_{2m}), "
    "downhill breaks (of r only) follow x = -v (t - t_{2m}).",
    "Long-time front: the paper writes x ~ +sqrt(2 v r0 t/theta_f); the front is at "
    "x ~ -sqrt(2 v r0 t/theta_f), negative (the pile grows toward x = -infinity).",
    "Axisymmetric 3-D pile: the claim that the same equations hold ignores the geometric factor of "
    "radial spreading; it is not a feature of this model.",
]
"""The four slips of the paper listed in docs/model.md §4 (not to be copied)."""

FURTHER_SLIPS_IN_THE_PAPER = [
    "Eqs. (4) and (5) place the front at t_1 at x = -(v+v_u) r0/(v v_u theta_f), which is -t_1 "
    "(a time); the front at t_1 is at x = -v t_1 = -(v+v_u) r0/(v_u theta_f) = -lambda, as eq. (8) "
    "with m = 1 and the zero of r = r0 + k theta_f x both say.",
    "Eq. (10) prints the arguments of h as (region, 0); the second argument is t.",
]
"""Slips found while checking the paper that docs/model.md §4 does not list."""


def _is_real(value) -> bool:
    """True for a real number that is not a bool."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _check_real(name, value, *, minimum=None, strict=False):
    """Validate a finite real number (not a bool), optionally bounded below; return it unchanged."""
    if not _is_real(value):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    if not isinstance(value, numbers.Rational) and not math.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if minimum is not None:
        if strict and not value > minimum:
            raise ValueError(f"{name} must be > {minimum}, got {value!r}")
        if not strict and not value >= minimum:
            raise ValueError(f"{name} must be >= {minimum}, got {value!r}")
    return value


def _check_index(name, value, minimum):
    """Validate an integer index >= minimum (bools refused); return it as an int."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def _largest_true(pred, guess) -> int:
    """The largest m >= 0 with pred(m) true, for pred true on 0..M and false beyond.

    ``guess`` is any estimate (it only affects speed): gallop from it, then bisect.
    pred(0) must be true.
    """
    g = 0
    try:
        if guess is not None and math.isfinite(guess) and guess > 0:
            g = int(guess)
    except (OverflowError, ValueError, TypeError):
        g = 0
    if pred(g):
        lo, step = g, 1
        hi = lo + step
        while pred(hi):
            lo = hi
            step *= 2
            hi = lo + step
    else:
        hi, step = g, 1
        lo = hi - 1
        while lo > 0 and not pred(lo):
            hi = lo
            step *= 2
            lo = max(0, hi - step)
    # invariant: pred(lo) and not pred(hi)
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if pred(mid):
            lo = mid
        else:
            hi = mid
    return lo


def _float_or_none(compute):
    """``compute()``, or None when it overflows, fails or is not finite (for the float-only
    asymptotics).
    """
    try:
        value = compute()
    except (OverflowError, ValueError, ZeroDivisionError, TypeError):
        return None
    return value if math.isfinite(value) else None


class PouringSolution:
    """The exact solution for constant pouring r0 onto an empty floor at a wall (docs/model.md §4).

    Written from the paper's eqs. (3)-(13) with its slips corrected; it imports nothing from the
    engine, so the tests can use it as an independent oracle. Immutable and hashable.

    Parameters
    ----------
    v, v_u, theta_f, r0 : int, Fraction or float
        The rolling speed, the uphill speed, the repose slope and the inflow, all positive and
        finite. Ints and Fractions make an exact solution (every result a Fraction), any float makes
        a float one.

    Attributes
    ----------
    v, v_u, theta_f, r0 : number
        The parameters, as Fractions or floats.
    k : number
        ``v_u / (v + v_u)``.
    exact : bool
        True when every result is a Fraction.

    Raises
    ------
    ValueError
        A parameter that is not a real number, or is not positive and finite.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> s = PouringSolution(1, 2, 1, 1)
    >>> s.k, s.layer_width, s.time_scale, s.exact
    (Fraction(2, 3), Fraction(3, 2), Fraction(9, 4), True)
    >>> PouringSolution(1, 2, 0, 1)
    Traceback (most recent call last):
    ...
    ValueError: theta_f must be a positive number, got 0
    """

    __slots__ = ("v", "v_u", "theta_f", "r0", "k", "exact", "_zero", "_lam", "_tau", "_A")

    # the slots, for a type checker (``__init__`` sets them through ``object.__setattr__``)
    v: Value
    v_u: Value
    theta_f: Value
    r0: Value
    k: Value
    exact: bool
    _zero: Value
    _lam: Value
    _tau: Value
    _A: Value

    def __init__(self, v: Number, v_u: Number, theta_f: Number, r0: Number) -> None:
        raw = (("v", v), ("v_u", v_u), ("theta_f", theta_f), ("r0", r0))
        exact = True
        for name, value in raw:
            if not _is_real(value):
                raise ValueError(f"{name} must be a positive number, got {value!r}")
            if not isinstance(value, numbers.Rational):
                if not math.isfinite(value):
                    raise ValueError(f"{name} must be a positive finite number, got {value!r}")
                exact = False
            if not value > 0:                               # type: ignore[operator]  # numbers.Rational
                raise ValueError(f"{name} must be a positive number, got {value!r}")
        conv = (lambda a: Fraction(int(a)) if isinstance(a, numbers.Integral) else Fraction(a)) \
            if exact else float
        vv, vu, th, r = (conv(value) for _, value in raw)
        for name, value in (("v", vv), ("v_u", vu), ("theta_f", th), ("r0", r),
                            ("exact", exact), ("k", vu / (vv + vu)), ("_zero", r - r),
                            ("_lam", (vv + vu) * r / (vu * th)),
                            ("_tau", (vv + vu) ** 2 * r / (vv * vu ** 2 * th)),
                            ("_A", (vv + vu) * r / (vv * vu ** 2 * th))):
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"PouringSolution is immutable; cannot set {name}")

    def __repr__(self):
        return (f"PouringSolution(v={self.v!r}, v_u={self.v_u!r}, theta_f={self.theta_f!r}, "
                f"r0={self.r0!r})")

    def __eq__(self, other):
        if not isinstance(other, PouringSolution):
            return NotImplemented
        return (self.v, self.v_u, self.theta_f, self.r0, self.exact) == \
            (other.v, other.v_u, other.theta_f, other.r0, other.exact)

    def __hash__(self):
        return hash((self.v, self.v_u, self.theta_f, self.r0, self.exact))

    @classmethod
    def from_model(cls, model: Any, r0: Number) -> PouringSolution:
        """Build from any object with attributes ``v``, ``v_u`` and ``theta_f`` (duck-typed).

        Parameters
        ----------
        model : object
            A ``ThickFlow``, or anything with ``v``, ``v_u`` and ``theta_f``.
        r0 : number
            The inflow.

        Returns
        -------
        PouringSolution
            The solution for those parameters.

        Raises
        ------
        TypeError
            ``model`` lacks one of the attributes.
        ValueError
            A parameter is not positive and finite.

        Examples
        --------
        >>> from types import SimpleNamespace
        >>> PouringSolution.from_model(SimpleNamespace(v=1, v_u=2, theta_f=3), 4)
        PouringSolution(v=Fraction(1, 1), v_u=Fraction(2, 1), theta_f=Fraction(3, 1), r0=Fraction(4, 1))
        """
        try:
            v, v_u, theta_f = model.v, model.v_u, model.theta_f
        except AttributeError as exc:
            raise TypeError(f"model must have attributes v, v_u and theta_f ({exc})") from None
        return cls(v, v_u, theta_f, r0)

    # ------------------------------------------------------------------ scales

    @property
    def layer_width(self) -> Value:
        """The layer width ``lambda = (v + v_u) r0 / (v_u theta_f)``: the spacing of the stall positions (eq. 8).

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).layer_width
        Fraction(3, 2)
        """
        return self._lam

    @property
    def time_scale(self) -> Value:
        """The time scale ``tau = (v + v_u)^2 r0 / (v v_u^2 theta_f)``, equal to t_2 (eq. 7).

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.time_scale, s.time_scale == s.event_time(2)
        (Fraction(9, 4), True)
        """
        return self._tau

    def V(self, m: int) -> Value:
        """The paper's script V of eq. (6): ``V_m = m v + (m + 1) v_u``.

        Parameters
        ----------
        m : int
            The segment index, >= 0.

        Returns
        -------
        number
            V_m.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 0.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).V(3)
        Fraction(11, 1)
        """
        m = _check_index("m", m, 0)
        return m * self.v + (m + 1) * self.v_u

    def _zero_like(self, *values):
        """Zero in the number type of the solution and of ``values`` (a float as soon as one of them
        is).
        """
        z = self._zero
        for a in values:
            z = z + (a - a)
        return z

    # ------------------------------------------------------------------ events

    def _t_odd(self, m):
        """t_{2m-1} (eq. 7); 0 at m = 0."""
        return m * ((m - 1) * self.v + (m + 1) * self.v_u) * self._A / 2

    def _t_even(self, m):
        """t_{2m} = (m(m+1)/2) tau (eq. 7); 0 at m = 0."""
        return (m * (m + 1) // 2) * self._tau

    def event_time(self, n: int) -> Value:
        """The event time t_n of eq. (7).

        ``t_{2m-1} = (m/2)(v+v_u)((m-1) v + (m+1) v_u) r0 / (v v_u^2 theta_f)`` (a downhill break reaches
        the front, at ``-m lambda``) and ``t_{2m} = (m(m+1)/2)(v+v_u)^2 r0 / (v v_u^2 theta_f)`` (an uphill
        break reaches the wall); ``t_0 = 0``.

        Parameters
        ----------
        n : int
            The event index, >= 0.

        Returns
        -------
        number
            t_n.

        Raises
        ------
        ValueError
            ``n`` is not an int >= 0.

        Notes
        -----
        Runtime complexity: O(1) arithmetic operations (on numbers of O(log n) digits).

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> [s.event_time(n) for n in range(5)]
        [Fraction(0, 1), Fraction(3, 2), Fraction(9, 4), Fraction(21, 4), Fraction(27, 4)]
        """
        n = _check_index("n", n, 0)
        if n % 2:
            return self._t_odd((n + 1) // 2)
        return self._t_even(n // 2)

    def event_x(self, n: int) -> Value:
        """Where event n happens.

        Parameters
        ----------
        n : int
            The event index, >= 0.

        Returns
        -------
        number
            ``-m lambda`` (the front) for ``n = 2m - 1`` (eq. 8), and 0 (the wall) for even n.

        Raises
        ------
        ValueError
            ``n`` is not an int >= 0.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> [s.event_x(n) for n in range(4)]
        [Fraction(0, 1), Fraction(-3, 2), Fraction(0, 1), Fraction(-3, 1)]
        """
        n = _check_index("n", n, 0)
        if n % 2:
            return -((n + 1) // 2) * self._lam
        return self._zero

    def segment_index(self, t: Value) -> int:
        """The front's segment of eq. (6) at time t: the m >= 0 with t_{2m-1} <= t < t_{2m+1}.

        Parameters
        ----------
        t : number
            A time >= 0 (m = 0 on [0, t_1)).

        Returns
        -------
        int
            m.

        Raises
        ------
        ValueError
            ``t`` is negative or not a finite real number.

        Notes
        -----
        Exact for exact t: a float estimate from the quadratic is corrected by exact comparisons.
        Runtime complexity: O(log m) exact comparisons.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> [s.segment_index(s.event_time(n)) for n in range(7)]
        [0, 1, 1, 2, 2, 3, 3]
        >>> from fractions import Fraction as F
        >>> s.segment_index(s.event_time(5) - F(1, 10**30))
        2
        """
        _check_real("t", t, minimum=0)
        v, vu = self.v, self.v_u
        # t_{2m-1} = (A/2)((v+v_u) m^2 + (v_u - v) m): positive root as the estimate
        guess = _float_or_none(lambda: (-(float(vu) - float(v)) + math.sqrt(
            (float(vu) - float(v)) ** 2 + 8 * float(v + vu) * float(t) / float(self._A)))
            / (2 * float(v + vu)))
        return _largest_true(lambda m: self._t_odd(m) <= t, guess)

    # ------------------------------------------------------------------ the front

    def front_on_segment(self, m: int, t: Value) -> Value:
        """Segment m of eq. (6), without a range check.

        ``x = -(m(m+1)/2)(v+v_u)^2 r0 / (v_u V_m theta_f) - v v_u t / V_m``, valid for
        t_{2m-1} <= t <= t_{2m+1}; equivalently ``x = -v v_u (t + t_{2m}) / V_m``.

        Parameters
        ----------
        m : int
            The segment, >= 0.
        t : number
            The time.

        Returns
        -------
        number
            x of the line at t.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 0, or ``t`` is not a finite real number.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.front_on_segment(1, 2), s.front_on_segment(1, 2) == s.front(2)
        (Fraction(-17, 10), True)
        """
        m = _check_index("m", m, 0)
        _check_real("t", t)
        Vm = self.V(m)
        return (-(m * (m + 1) // 2) * (self.v + self.v_u) ** 2 * self.r0
                / (self.v_u * Vm * self.theta_f) - self.v * self.v_u * t / Vm)

    def front(self, t: Value) -> Value:
        """The place of the front at time t (eq. 6 on its segment; ``x = -v t`` on [0, t_1), eq. 3).

        Parameters
        ----------
        t : number
            A time >= 0.

        Returns
        -------
        number
            x of the front.

        Raises
        ------
        ValueError
            ``t`` is negative or not a finite real number.

        Notes
        -----
        Runtime complexity: that of ``segment_index``.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.front(1), s.front(s.event_time(1)), s.front(s.event_time(2))
        (Fraction(-1, 1), Fraction(-3, 2), Fraction(-9, 5))
        """
        return self.front_on_segment(self.segment_index(t), t)

    def front_speed(self, t: Value) -> Value:
        """The front's speed dx/dt: ``-v v_u / V_m`` on segment m (eq. 6).

        Parameters
        ----------
        t : number
            A time >= 0; at an event time the right-hand derivative is returned.

        Returns
        -------
        number
            The speed (negative: the front moves away from the wall).

        Raises
        ------
        ValueError
            ``t`` is negative or not a finite real number.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.front_speed(0), s.front_speed(s.event_time(1))
        (Fraction(-1, 1), Fraction(-2, 5))
        """
        m = self.segment_index(t)
        return -self.v * self.v_u / self.V(m)

    def v_d(self) -> Value:
        """The front's speed on t_1 < t < t_3, as a magnitude: ``v_d = v v_u / (v + 2 v_u)`` (eq. 6, m = 1).

        The paper's text says ``v_d = v_u / (v + 2 v_u)``: a slip (not even a speed; see
        ``SLIPS_IN_THE_PAPER``). The front moves at ``-v_d``.

        Returns
        -------
        number
            v_d > 0.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).v_d()
        Fraction(2, 5)
        """
        return self.v * self.v_u / (self.v + 2 * self.v_u)

    first_front_speed_after_switch = v_d

    def stall_position(self, m: int) -> Value:
        """The stall position ``x(t_{2m-1}) = -m (v + v_u) r0 / (v_u theta_f) = -m lambda`` (eq. 8).

        Parameters
        ----------
        m : int
            The stall, >= 0 (m = 0 gives 0, at t = 0).

        Returns
        -------
        number
            x of the front at t_{2m-1}.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 0.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).stall_position(2)
        Fraction(-3, 1)
        """
        m = _check_index("m", m, 0)
        return -m * self._lam

    def uphill_break_x(self, m: int, t: Value) -> Value:
        """The uphill break line ``x = v_u (t - t_{2m})``, emitted by the front at t_{2m-1}.

        It leaves the front (at ``-m lambda``) at t_{2m-1} and reaches the wall at t_{2m}. In the paper's
        Fig. 2 these are the solid lines (its caption swaps v and v_u).

        Parameters
        ----------
        m : int
            The break's index, >= 0.
        t : number
            The time.

        Returns
        -------
        number
            x of the line at t (no range check).

        Raises
        ------
        ValueError
            ``m`` is not an int >= 0, or ``t`` is not a finite real number.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.uphill_break_x(1, 2), s.uphill_break_x(1, s.event_time(1)) == s.stall_position(1)
        (Fraction(-1, 2), True)
        """
        m = _check_index("m", m, 0)
        _check_real("t", t)
        return self.v_u * (t - self._t_even(m))

    def downhill_break_x(self, m: int, t: Value) -> Value:
        """The downhill break line ``x = -v (t - t_{2m})``, emitted by the wall at t_{2m}.

        It reaches the front at t_{2m+1}, at ``-(m+1) lambda``. In the paper's Fig. 2 these are the dashed
        lines (its caption swaps v and v_u).

        Parameters
        ----------
        m : int
            The break's index, >= 0.
        t : number
            The time.

        Returns
        -------
        number
            x of the line at t (no range check).

        Raises
        ------
        ValueError
            ``m`` is not an int >= 0, or ``t`` is not a finite real number.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.downhill_break_x(1, 3), s.downhill_break_x(1, s.event_time(3)) == s.stall_position(2)
        (Fraction(-3, 4), True)
        """
        m = _check_index("m", m, 0)
        _check_real("t", t)
        return -self.v * (t - self._t_even(m))

    # ------------------------------------------------------------------ region formulas

    def r_wall_region(self, m: int, x: Value) -> Value:
        """Eq. (9), first line: ``r = r0 + k theta_f x / m`` near the wall (no range check).

        Valid for t_{2m-2} < t < t_{2m} on ``max(-v (t - t_{2m-2}), v_u (t - t_{2m})) < x < 0``; it does
        not depend on t.

        Parameters
        ----------
        m : int
            The stage, >= 1.
        x : number
            The place.

        Returns
        -------
        number
            r there.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 1, or ``x`` is not a finite real number.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> PouringSolution(1, 2, 1, 1).r_wall_region(1, F(-1, 2))
        Fraction(2, 3)
        """
        m = _check_index("m", m, 1)
        _check_real("x", x)
        return self.r0 + self.k * self.theta_f * x / m

    def r_front_region(self, m: int, x: Value, t: Value) -> Value:
        """Eq. (9), second line: r behind the front (no range check).

        ``r = r0/2 + v_u V_m theta_f (x + v v_u t / V_m) / (m (m+1) (v+v_u)^2)``, valid for
        t_{2m-1} < t < t_{2m+1} on ``front(t) < x < min(-v (t - t_{2m}), v_u (t - t_{2m}))``.

        Parameters
        ----------
        m : int
            The segment, >= 1.
        x, t : number
            The place and the time.

        Returns
        -------
        number
            r there.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 1, or ``x`` or ``t`` is not a finite real number.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.r_front_region(1, F(-3, 2), 2), s.r_front_region(1, F(-3, 2), 2) == s.r(F(-3, 2), 2)
        (Fraction(1, 9), True)
        """
        m = _check_index("m", m, 1)
        _check_real("x", x)
        _check_real("t", t)
        Vm = self.V(m)
        return (self.r0 / 2 + self.v_u * Vm * self.theta_f * (x + self.v * self.v_u * t / Vm)
                / (m * (m + 1) * (self.v + self.v_u) ** 2))

    def h_region(self, m: int, x: Value, t: Value) -> Value:
        """Eq. (10): the static profile in region m (no range check).

        ``h = (m/2)(v+v_u) r0 / v_u + V_m theta_f (x + v v_u t / V_m) / ((m+1)(v+v_u))``, valid on
        ``v_u (t - t_{2m+2}) < x < v_u (t - t_{2m})`` and ``x >= front(t)``, m = 0, 1, 2, ...; its slope
        ``V_m theta_f / ((m+1)(v+v_u))`` is ``slope(m + 1)``.

        Parameters
        ----------
        m : int
            The region, >= 0.
        x, t : number
            The place and the time.

        Returns
        -------
        number
            h there.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 0, or ``x`` or ``t`` is not a finite real number.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.h_region(1, -1, 2), s.h_region(1, -1, 2) == s.h(-1, 2)
        (Fraction(7, 12), True)
        """
        m = _check_index("m", m, 0)
        _check_real("x", x)
        _check_real("t", t)
        Vm = self.V(m)
        return ((m * (self.v + self.v_u) * self.r0) / (2 * self.v_u)
                + Vm * self.theta_f * (x + self.v * self.v_u * t / Vm)
                / ((m + 1) * (self.v + self.v_u)))

    # ------------------------------------------------------------------ profiles

    def _check_xt(self, x, t):
        """Check a place ``x <= 0`` and a time ``t >= 0`` (ValueError otherwise)."""
        _check_real("x", x)
        if x > 0:
            raise ValueError(f"x must be <= 0 (the domain is x <= 0), got {x!r}")
        _check_real("t", t, minimum=0)

    def breakpoints(self, t: Value) -> list[Value]:
        """The places in [front(t), 0] between which r and h are both linear.

        On [0, t_1) these are the front and the wall. On [t_{2m-1}, t_{2m}) the uphill break
        ``v_u (t - t_{2m})`` (of r and h) lies between them; on [t_{2m}, t_{2m+1}) the downhill break
        ``-v (t - t_{2m})`` (of r only).

        Parameters
        ----------
        t : number
            A time >= 0.

        Returns
        -------
        list
            The breakpoints' x, ascending.

        Raises
        ------
        ValueError
            ``t`` is negative or not a finite real number.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).breakpoints(2)
        [Fraction(-17, 10), Fraction(-1, 2), Fraction(0, 1)]
        """
        m = self.segment_index(t)
        xf = self.front_on_segment(m, t)
        zero = self._zero_like(t)
        points = [xf]
        if m >= 1:
            tm = self._t_even(m)
            b = self.v_u * (t - tm) if t < tm else -self.v * (t - tm)
            if xf < b < zero:
                points.append(b)
        if points[-1] < zero:
            points.append(zero)
        return points

    def r(self, x: Value, t: Value) -> Value:
        """The thickness of the rolling layer at (x, t) (eqs. 3 and 9); 0 left of the front.

        On [0, t_1) (regime A) ``r = r0 + k theta_f x`` on front <= x <= 0. For m >= 1 and
        t_{2m-1} <= t < t_{2m+1}, with the break ``b = v_u (t - t_{2m})`` (t < t_{2m}) or
        ``b = -v (t - t_{2m})`` (t >= t_{2m}): ``r = r0 + k theta_f x / m'`` on b <= x <= 0 (m' = m before
        t_{2m}, m + 1 from t_{2m} on), and the second line of eq. (9) on front <= x < b. At the front the
        rolling side's value (the right-hand limit) is returned.

        Parameters
        ----------
        x : number
            A place <= 0.
        t : number
            A time >= 0.

        Returns
        -------
        number
            r(x, t).

        Raises
        ------
        ValueError
            ``x > 0``, ``t < 0``, or either not a finite real number.

        Notes
        -----
        Runtime complexity: that of ``segment_index``.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.r(0, 5), s.r(s.front(1), 1), s.r(s.front(3), 3), s.r(-10, 3)
        (Fraction(1, 1), Fraction(1, 3), Fraction(0, 1), Fraction(0, 1))
        """
        self._check_xt(x, t)
        m = self.segment_index(t)
        xf = self.front_on_segment(m, t)
        if x < xf:
            return self._zero_like(x, t)
        if m == 0:
            return self.r_wall_region(1, x)
        tm = self._t_even(m)
        if t < tm:
            b, wall_m = self.v_u * (t - tm), m
        else:
            b, wall_m = -self.v * (t - tm), m + 1
        if x >= b:
            return self.r_wall_region(wall_m, x)
        return self.r_front_region(m, x, t)

    def h(self, x: Value, t: Value) -> Value:
        """The static profile at (x, t) (eqs. 3 and 10); 0 left of the front.

        Region m of eq. (10) is ``v_u (t - t_{2m+2}) < x < v_u (t - t_{2m})`` (and x >= front); h is
        continuous, so either formula serves on a region boundary.

        Parameters
        ----------
        x : number
            A place <= 0.
        t : number
            A time >= 0.

        Returns
        -------
        number
            h(x, t).

        Raises
        ------
        ValueError
            ``x > 0``, ``t < 0``, or either not a finite real number.

        Notes
        -----
        Runtime complexity: O(log m) exact comparisons to find the region.

        Examples
        --------
        >>> s = PouringSolution(1, 2, 1, 1)
        >>> s.h(0, s.event_time(4)) == s.wall_height(2), s.h(s.front(7), 7), s.h(-10, 7)
        (True, Fraction(0, 1), Fraction(0, 1))
        """
        self._check_xt(x, t)
        xf = self.front(t)
        if x < xf:
            return self._zero_like(x, t)
        vu = self.v_u
        # largest j with v_u (t - t_{2j}) >= x, i.e. t_{2j} <= s = t - x / v_u
        guess = _float_or_none(lambda: (math.sqrt(
            1 + 8 * (float(t) - float(x) / float(vu)) / float(self._tau)) - 1) / 2)
        j = _largest_true(lambda j: vu * (t - self._t_even(j)) >= x, guess)
        return self.h_region(j, x, t)

    def slope(self, m: int) -> Value:
        """Eq. (12): the static slope ``theta = (1 - v / (m (v + v_u))) theta_f`` on t_{2m-3} < t < t_{2m}.

        It is the slope of region m - 1 of eq. (10) (for m = 1, on 0 < t < t_2).

        Parameters
        ----------
        m : int
            The layer, >= 1.

        Returns
        -------
        number
            The slope.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 1.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).slope(2)
        Fraction(5, 6)
        """
        m = _check_index("m", m, 1)
        return self.theta_f - self.v * self.theta_f / (m * (self.v + self.v_u))

    def slopes(self, ms: Any) -> Any:
        """Eq. (12) for an array of layers at once: ``slope(m)`` for each entry of ``ms``.

        Parameters
        ----------
        ms : numpy.ndarray of int
            The layers, each >= 1.

        Returns
        -------
        numpy.ndarray
            The slopes, as floats (the closed form evaluated in float arithmetic).

        Raises
        ------
        ValueError
            An entry of ``ms`` is below 1.

        Examples
        --------
        >>> import numpy as np
        >>> PouringSolution(1, 2, 1, 1).slopes(np.array([1, 2, 4])).round(6).tolist()
        [0.666667, 0.833333, 0.916667]
        """
        import numpy as np
        ms = np.asarray(ms)
        if ms.size and ms.min() < 1:
            raise ValueError(f"ms: every layer must be an int >= 1 (got {int(ms.min())})")
        theta_f, v, v_u = float(self.theta_f), float(self.v), float(self.v_u)
        return theta_f - v * theta_f / (ms * (v + v_u))

    def wall_height(self, m: int) -> Value:
        """Eq. (11): the height at the wall ``h(0, t_{2m}) = m (v + v_u) r0 / v_u``.

        Parameters
        ----------
        m : int
            The stage, >= 0.

        Returns
        -------
        number
            The height.

        Raises
        ------
        ValueError
            ``m`` is not an int >= 0.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).wall_height(2)
        Fraction(3, 1)
        """
        m = _check_index("m", m, 0)
        return m * (self.v + self.v_u) * self.r0 / self.v_u

    def mass(self, t: Value) -> Value:
        """The total of the grains, the integral of r + h over x <= 0: ``v r0 t`` (docs/model.md §1).

        Parameters
        ----------
        t : number
            A time >= 0.

        Returns
        -------
        number
            The mass, the flux v r0 through the wall times t.

        Raises
        ------
        ValueError
            ``t`` is negative or not a finite real number.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).mass(3)
        Fraction(3, 1)
        """
        _check_real("t", t, minimum=0)
        return self.v * self.r0 * t

    # ------------------------------------------------------------------ long times (floats)

    def front_asymptotic(self, t: Value) -> Value:
        """The long-time front ``x ~ -sqrt(2 v r0 t / theta_f)`` (the paper omits the minus sign; docs/model.md §7).

        Parameters
        ----------
        t : number
            A time >= 0.

        Returns
        -------
        float
            The asymptotic place of the front.

        Raises
        ------
        ValueError
            ``t`` is negative or not a finite real number.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).front_asymptotic(8)
        -4.0
        """
        _check_real("t", t, minimum=0)
        return -math.sqrt(2 * self.v * self.r0 * t / self.theta_f)

    def slope_deficit_asymptotic(self, t: Value) -> Value:
        """Eq. (13): ``theta_f - theta ~ (v / v_u) sqrt(r0 / (2 v theta_f t)) theta_f`` (docs/model.md §7).

        Parameters
        ----------
        t : number
            A time > 0.

        Returns
        -------
        float
            The asymptotic deficit of the slope below repose.

        Raises
        ------
        ValueError
            ``t`` is not positive, or not a finite real number.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).slope_deficit_asymptotic(2)
        0.25
        """
        _check_real("t", t, minimum=0, strict=True)
        return math.sqrt(self.r0 / (2 * self.v * self.theta_f * t)) * float(self.v / self.v_u) \
            * float(self.theta_f)

    def front_speed_asymptotic(self, t: Value) -> Value:
        """The long-time front speed ``~ -sqrt(v r0 / (2 theta_f t))``.

        Parameters
        ----------
        t : number
            A time > 0.

        Returns
        -------
        float
            The asymptotic speed of the front.

        Raises
        ------
        ValueError
            ``t`` is not positive, or not a finite real number.

        Examples
        --------
        >>> PouringSolution(1, 2, 1, 1).front_speed_asymptotic(2)
        -0.5
        """
        _check_real("t", t, minimum=0, strict=True)
        return -math.sqrt(self.v * self.r0 / (2 * self.theta_f * t))
