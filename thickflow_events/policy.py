"""The number policy: the one place where float mode's tolerances live.

A run is exact (ints and Fractions in) or float (floats in). The policy answers every question
whose answer depends on rounding:

- *Exact mode* has no tolerance anywhere: two numbers are the same when they are equal, a value is
  positive when it is > 0.
- *Float mode* treats numbers within rounding of each other as the same. Every allowance is
  relative to the problem's own scales, never absolute: lengths to the layer width lambda (or the
  domain, or the pile), times to the first event time, heights and thicknesses to the inflow and
  the pile, slopes to theta_f, speeds to v + v_u.

``ThickFlow.policy`` is the model's policy (it knows the speed and slope scales); a simulation
scales it to its own problem with ``for_run``. The engine asks it, it never writes a tolerance.

>>> from fractions import Fraction
>>> p = ExactPolicy()
>>> p.same(Fraction(1, 3), Fraction(1, 3), "x"), p.slack("t", 5)
(True, 0)
>>> f = FloatPolicy(slope=0.5, speed=1.3).for_run(length=2.6, time=8.7, height=1.0)
>>> f.same(1.0, 1.0 + 1e-15, "x"), f.same(1.0, 1.001, "x")
(True, False)
"""

from __future__ import annotations

from .errors import UnsupportedRegimeError

__all__ = ["ExactPolicy", "FloatPolicy", "ROUNDING", "LAW_ROUNDING", "THRESHOLD_ROUNDING", "SLOPE_ROUNDING", "DOUBT_LIMIT", "R_ROUNDING", "CANCEL_ROUNDING", "OFFSET_ROUNDING", "REPOSE_ROUNDING", "OFFSET_RELATIVE", "CHECK_ALLOWANCE"]

#: Relative allowance for positions, times, heights and thicknesses in float mode: far above the
#: rounding of a few hundred operations, far below any physical difference the laws resolve.
ROUNDING = 1e-10

#: Relative allowance when a law compares a computed speed or slope with one of the model's own
#: constants (v, v_u, k theta_f), where a law's range begins or ends.
LAW_ROUNDING = 1e-8

#: Relative allowance when a slope is compared with a threshold that decides a regime (R_x against
#: k theta_f): late in a long run the physics lies in differences of 1e-12 and less, so it stays tight.
THRESHOLD_ROUNDING = 1e-12

#: The rounding of an offset from the repose slope that was computed from a slope: a few ulps of
#: theta_f. Two emissions closer than this (and than OFFSET_RELATIVE of themselves) are one.
OFFSET_ROUNDING = 1e-15

#: The rounding of an offset that exact arithmetic would make 0 (the repose slope itself), after
#: the events that carried it: a few hundred ulps of theta_f. An offset within it gives no rate
#: of r in the detachment certificate and no r_x at an empty edge; a genuine offset of a long run
#: decays like theta_f / m, which stays far above it.
REPOSE_ROUNDING = 1e-13

#: The relative rounding of an offset that a law recomputed along another path (a front's deficit
#: after a downhill arrival left its speed unchanged but for rounding): a few thousand ulps.
#: Consecutive offsets of a long run differ by about 1/m of themselves, far more than this.
OFFSET_RELATIVE = 1e-12

#: How many rounding allowances an invariant (``checks.py``) may be off in float mode: rounding
#: accumulates over a run.
CHECK_ALLOWANCE = 100

#: How many roundings of its own time a zero of r must come before its break meets an edge,
#: within the rounding of times, to be the break's own zero and not the edge's: r would reach the
#: edge that many of its roundings below 0, a state the laws forbid. In the differential fuzz,
#: zeros that are the edge's in exact arithmetic came at most 12 of them early (a run with
#: v_u / v = 1000, whose places carry errors that ratio amplifies); genuine ones 180 and 4,800.
ZERO_LEAD = 50

#: The relative rounding of r = u - c t - k h against the size of its terms: a few thousand ulps,
#: as the terms carry the rounding of every event that moved the breaks since (10^4 time units and
#: a few hundred events leave it near 500 ulps).
R_ROUNDING = 1e-12

#: The relative rounding of a difference that exact arithmetic makes 0 (r = u - c t - k h on a
#: break, r_x beside an empty edge) against the size of its terms, within which ``cancelled`` takes
#: it for 0 (450 to 900 ulps of the terms). The residues measured where exact arithmetic gives 0,
#: over the differential fuzz, are at most 6e-14 of the terms; a thin wedge of rolling grains late
#: in a run has r of 3.5e-13 to 1e-12 of them, and taking it for 0 detaches and freezes what still
#: rolls. Tighter than R_ROUNDING, which bounds the rounding of r where it is compared with
#: other numbers.
CANCEL_ROUNDING = 1e-13

#: The largest rounding of a decay time (r / rate), relative to the time: beyond it two events are
#: distinct whatever the rounding of r.
DOUBT_LIMIT = 1e-6

#: Relative allowance for deciding whether an emitted slope differs from the one already emitted
#: (a new break) in float mode. Consecutive layers of a long run differ by about theta_f / m^2, so
#: this one must stay within a few ulps.
SLOPE_ROUNDING = 1e-14


class ExactPolicy:
    """Exact arithmetic: no tolerance anywhere."""

    exact = True
    __slots__ = ()

    def for_run(self, *, length, time, height) -> "ExactPolicy":
        """The same policy (exact mode has no scales to set)."""
        return self

    def slack(self, what: str, value=0):
        """The rounding allowance for a quantity ``what`` near ``value``: always 0."""
        return 0

    def relative(self, value):
        """The allowance for comparing with the model constant ``value``: always 0."""
        return 0

    def threshold(self, value):
        """The allowance for comparing a slope with the regime threshold ``value``: always 0."""
        return 0

    def slope_rounding(self, height, width):
        """The rounding of a slope read off two heights ``width`` apart: none."""
        return 0

    def doubt(self, magnitude, rate, when):
        """The rounding of the time at which r decays to 0 at ``rate``: none."""
        return 0

    def r_rounding(self, magnitude):
        """The rounding of r computed from terms of size ``magnitude``: none."""
        return 0

    def place_rounding(self, x, speed, t, r_slope=0, r_rounding=0):
        """The rounding of the place of a point moving at ``speed`` (0 in exact mode)."""
        return 0

    def meeting_doubt(self, x, closing, when):
        """The rounding of the time two points meet (0 in exact mode)."""
        return 0

    def zero_before(self, hit, end, end_doubt, doubt) -> bool:
        """True when r reaches 0 at ``hit``, before its break meets an edge at ``end``: ``hit < end``."""
        return hit < end

    def same(self, a, b, what: str) -> bool:
        """``a == b``."""
        return a == b

    def same_place(self, a, b, speed, doubt) -> bool:
        """``a == b`` (a time known to its ``doubt`` is exact here)."""
        return a == b

    def same_time(self, a, b, doubt) -> bool:
        """``a == b`` (a certificate's ``doubt`` is 0 here)."""
        return a == b

    def same_slope(self, a, b) -> bool:
        """``a == b``."""
        return a == b

    def same_offset(self, a, b, rounding=0) -> bool:
        """``a == b``."""
        return a == b

    def repose_offset(self, value):
        """``value``."""
        return value

    def repose_offsets(self, values) -> list:
        """``repose_offset`` of each value, as a list."""
        return list(values)

    def positive(self, value, what: str, scale=0) -> bool:
        """``value > 0``."""
        return value > 0

    def negative(self, value, what: str, scale=0) -> bool:
        """``value < 0``."""
        return value < 0

    def cancelled(self, value, size) -> bool:
        """``value == 0``."""
        return value == 0

    def not_before(self, when, now, doubt=0):
        """A certificate's time. In exact mode it can never be before now."""
        if when < now:
            raise AssertionError(f"an event scheduled at {when}, before the current time {now}")
        return when

    def __repr__(self):
        return "ExactPolicy()"


class FloatPolicy:
    """Float arithmetic: numbers within rounding of each other, relative to the problem's scales, are the same.

    ``slope`` and ``speed`` come from the model (theta_f and v + v_u); ``length``, ``time`` and
    ``height`` from the run (``for_run``).
    """

    exact = False
    __slots__ = ("scales",)

    def __init__(self, *, slope, speed, length=None, time=None, height=None):
        self.scales = {"slope": abs(slope), "speed": abs(speed),
                       "x": abs(length) if length else 1.0,
                       "t": abs(time) if time else 1.0,
                       "r": abs(height) if height else 1.0}

    def for_run(self, *, length, time, height) -> "FloatPolicy":
        """This policy with the run's own length, time and height scales (each must be > 0)."""
        s = self.scales
        return FloatPolicy(slope=s["slope"], speed=s["speed"], length=length, time=time, height=height)

    def slack(self, what: str, value=0.0) -> float:
        """Rounding allowance for a quantity of kind ``what`` ('x', 't', 'r', 'slope', 'speed') near ``value``.

        It is ``ROUNDING`` times the larger of |value| and the problem's scale for that kind.
        """
        scale = self.scales[what]
        v = abs(value)
        return ROUNDING * (v if v > scale else scale)

    def relative(self, value) -> float:
        """The allowance for comparing a computed speed or slope with the model constant ``value``."""
        return LAW_ROUNDING * abs(value)

    def threshold(self, value) -> float:
        """The allowance for comparing a slope with the regime threshold ``value`` (a few ulps)."""
        return THRESHOLD_ROUNDING * abs(value)

    def slope_rounding(self, height, width) -> float:
        """The rounding of a slope read off two heights of size ``height``, ``width`` apart: each
        height is known to ``R_ROUNDING`` of itself (they are values of h the zones left), so the
        slope to ``2 R_ROUNDING |height| / width``, which is large on a narrow stretch. 0 when
        ``width`` is None (a slope given by a law, not read off heights)."""
        return 2 * R_ROUNDING * abs(height) / width if width else 0.0

    def doubt(self, magnitude, rate, when) -> float:
        """The rounding of the time ``when`` at which r decays to 0 at ``rate`` (< 0).

        r is computed from terms of size ``magnitude`` (``laws.rolling_magnitude``), so it is known
        to ``R_ROUNDING * magnitude``; over the rate that is the rounding of the time, never more
        than ``DOUBT_LIMIT`` of the time itself."""
        return min(R_ROUNDING * magnitude / -rate, DOUBT_LIMIT * max(abs(when), self.scales["t"]))

    def zero_before(self, hit, end, end_doubt, doubt) -> bool:
        """True when a zero of r at ``hit`` (known to ``doubt``) comes before its break meets an edge
        at ``end`` (known to ``end_doubt``, ``meeting_doubt``), and is the break's, not the edge's.

        Beyond both roundings and the rounding of times it is the break's. Within the rounding of
        times it is still the break's when it comes more than ``ZERO_LEAD`` of its own roundings
        early: r would reach the edge that far below 0, a state the laws forbid. Otherwise it is
        the edge's own zero, which exact arithmetic may put at the same instant."""
        if not hit < end - end_doubt - doubt:
            return False
        return hit < end - self.slack("t", end) - doubt or end - hit > ZERO_LEAD * doubt

    def r_rounding(self, magnitude) -> float:
        """The rounding of r = u - c t - k h computed from terms of size ``magnitude``
        (``laws.rolling_magnitude``): ``R_ROUNDING`` of them, the rounding ``doubt`` divides by the
        rate of r. Unlike ``slack('r', ...)`` it has no floor at the problem's height scale: a
        small zone low on a tall pile has small terms, and r there is known to far less than a
        rounding of the pile's heights."""
        return R_ROUNDING * abs(magnitude)

    def place_rounding(self, x, speed, t, r_slope=0.0, r_rounding=0.0) -> float:
        """The rounding of the place x of a point moving at ``speed``, seen at time t: ``R_ROUNDING``
        of the larger of |x| and the length scale, plus the distance it moves in the rounding of
        t; never more than ``slack('x', x)``. A slow point is known where it is to far less than
        the rounding of lengths, which a point that moves at the speed scale needs.

        Where r has the slope ``r_slope`` beside the point, its place is known no better than the
        distance over which r changes by its own rounding ``r_rounding``: a point put elsewhere
        within its rounding must not read an r beyond r's."""
        own = R_ROUNDING * max(abs(x), self.scales["x"]) + abs(speed) * self.slack("t", t)
        limit = self.slack("x", x)
        if r_slope and abs(r_slope) * limit > r_rounding:
            limit = r_rounding / abs(r_slope)
        return own if own < limit else limit

    def meeting_doubt(self, x, closing, when) -> float:
        """The rounding of the time ``when`` at which two points near x, closing at speed
        ``closing``, meet: their gap is known to ``R_ROUNDING`` of the larger of |x| and the length
        scale, so the time to that over the closing speed, which is large when they move almost
        together; never more than ``DOUBT_LIMIT`` of the time itself."""
        gap = R_ROUNDING * max(abs(x), self.scales["x"])
        limit = DOUBT_LIMIT * max(abs(when), self.scales["t"])
        return gap / abs(closing) if abs(closing) * limit > gap else limit

    def same(self, a, b, what: str) -> bool:
        """True when a and b differ by no more than rounding."""
        return abs(a - b) <= self.slack(what, a)

    def same_place(self, a, b, speed, doubt) -> bool:
        """True when two places of a point moving at ``speed`` agree to the rounding of places, or
        to the distance it moves in ``doubt``, the rounding of the time it is at them (a
        certificate's doubt)."""
        return abs(a - b) <= self.slack("x", a) or abs(a - b) <= abs(speed) * doubt

    def same_time(self, a, b, doubt) -> bool:
        """True when two times of one event agree to the rounding of times, or to ``doubt``, the
        rounding of the time its certificate computed (a time at which r falls to 0 is known only
        to r's rounding over its rate)."""
        return abs(a - b) <= self.slack("t", a) or abs(a - b) <= doubt

    def same_slope(self, a, b) -> bool:
        """True when two slopes differ by a few ulps only (the same emission, not a new break)."""
        return abs(a - b) <= SLOPE_ROUNDING * (abs(a) + self.scales["slope"])

    def same_offset(self, a, b, rounding=0.0) -> bool:
        """True when two offsets from the repose slope (deficits or excesses) differ by a few ulps of
        themselves only: the same emission. Late in a run they are tiny, and so is their rounding.
        ``rounding``: the offset's own rounding when a law computed it from a slope read off two
        heights (``laws.front_deficit_rounding``), which two readings of one slope may differ by."""
        return abs(a - b) <= (OFFSET_RELATIVE * max(abs(a), abs(b)) + OFFSET_ROUNDING * self.scales["slope"]
                              + rounding)

    def repose_offset(self, value):
        """An offset as the laws read it: 0 when it is 0 but for its rounding (``REPOSE_ROUNDING``
        of the slope scale: the repose slope itself, not a tiny offset from it), else ``value``."""
        return 0.0 if abs(value) <= REPOSE_ROUNDING * self.scales["slope"] else value

    def repose_offsets(self, values) -> list:
        """``repose_offset`` of each value, as a list (one call for a whole family)."""
        cut = REPOSE_ROUNDING * self.scales["slope"]
        return [0.0 if abs(value) <= cut else value for value in values]

    def positive(self, value, what: str, scale=0.0) -> bool:
        """True when value is above rounding (of a quantity of size ``scale``)."""
        return value > self.slack(what, scale)

    def cancelled(self, value, size) -> bool:
        """True when ``value``, a difference of terms of this ``size``, is 0 but for their rounding
        (``CANCEL_ROUNDING`` of them)."""
        return abs(value) <= CANCEL_ROUNDING * size

    def negative(self, value, what: str, scale=0.0) -> bool:
        """True when value is below minus rounding (of a quantity of size ``scale``)."""
        return value < -self.slack(what, scale)

    def not_before(self, when, now, doubt=0):
        """A certificate's time, clamped to now when rounding (and the certificate's own ``doubt``)
        put it just before."""
        if when < now:
            if now - when > self.slack("t", now) + doubt:
                raise UnsupportedRegimeError(
                    law="float number policy (docs/model.md §3.6)",
                    detail=f"an event falls at {when}, before the current time {now}: rounding has "
                           f"let the state drift past it; run this scenario in exact arithmetic")
            return now
        return when

    def __repr__(self):
        return f"FloatPolicy({self.scales})"
