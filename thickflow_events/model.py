"""The model's parameters: ``ThickFlow(v, v_u, theta_f)``.

A ``ThickFlow`` is an immutable value. It fixes the run's number type once (see
``thickflow_events.numbers``) and carries the derived constants of docs/model.md §2,
``k = v_u / (v + v_u)`` and ``c = v k theta_f``, computed by ``thickflow_events.laws``.
"""

from __future__ import annotations

from . import laws
from .numbers import EXACT, decide_mode, kind_of, positive, rational_type, to_mode
from .policy import ExactPolicy, FloatPolicy

__all__ = ["ThickFlow"]


class ThickFlow:
    """Parameters of the thick-flow equations (docs/model.md §1).

    ``v``: speed of the rolling grains (downhill); ``v_u``: speed of the uphill characteristics;
    ``theta_f``: the repose slope. All must be positive. ints and Fractions give an exact model,
    floats a float model; ``exact=True`` or ``exact=False`` forces the choice. ``backend='gmpy2'``
    (extra ``fast``) does the exact arithmetic with ``gmpy2.mpq``: the same rationals, several times
    faster; the values it gives are then ``mpq``, equal to (and hashing like) the Fractions.

    >>> from fractions import Fraction
    >>> m = ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2))
    >>> m.exact, m.k, m.c
    (True, Fraction(10, 13), Fraction(3, 26))
    """

    __slots__ = ("v", "v_u", "theta_f", "mode", "backend", "rational", "k", "c", "k_theta", "vu_theta",
                 "wall_gain", "zero", "policy")

    def __init__(self, v, v_u, theta_f, *, exact: bool | None = None, backend: str = "fractions"):
        raw = {"v": v, "v_u": v_u, "theta_f": theta_f}
        for name, value in raw.items():
            kind_of(value, name)
            positive(value, name)
        if exact not in (None, True, False):
            raise TypeError(f"exact must be True, False or None (got {exact!r})")
        mode = decide_mode(raw, exact)
        rational = rational_type(backend)
        vals = {name: to_mode(value, mode, name, rational) for name, value in raw.items()}
        derived = laws.derived_constants(vals["v"], vals["v_u"], vals["theta_f"])
        policy = (ExactPolicy() if mode == EXACT
                  else FloatPolicy(slope=vals["theta_f"], speed=vals["v"] + vals["v_u"]))
        for name, value in (*vals.items(), *derived.items(), ("mode", mode), ("backend", backend),
                            ("rational", rational), ("zero", to_mode(0, mode, "zero", rational)),
                            ("policy", policy)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"ThickFlow is immutable; make a new one instead of setting {name}")

    @property
    def exact(self) -> bool:
        """True when every number of a run with this model is a Fraction."""
        return self.mode == EXACT

    def number(self, value, name: str):
        """Bring a user value into this model's number type (a float in exact mode raises TypeError)."""
        return to_mode(value, self.mode, name, self.rational)

    def __eq__(self, other):
        if not isinstance(other, ThickFlow):
            return NotImplemented
        return ((self.v, self.v_u, self.theta_f, self.mode, self.backend)
                == (other.v, other.v_u, other.theta_f, other.mode, other.backend))

    def __hash__(self):
        return hash((self.v, self.v_u, self.theta_f, self.mode, self.backend))

    def __repr__(self):
        return f"ThickFlow(v={self.v!r}, v_u={self.v_u!r}, theta_f={self.theta_f!r})"

    def __reduce__(self):
        return (_rebuild, (self.v, self.v_u, self.theta_f, self.exact, self.backend))


def _rebuild(v, v_u, theta_f, exact, backend="fractions"):
    return ThickFlow(v, v_u, theta_f, exact=exact, backend=backend)
