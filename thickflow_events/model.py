"""The model's parameters: ``ThickFlow(v, v_u, theta_f)``.

A ``ThickFlow`` is an immutable value. It fixes the run's number type once (see
``thickflow_events.numbers``) and carries the derived constants of docs/model.md §2,
``k = v_u / (v + v_u)`` and ``c = v k theta_f``, computed by ``thickflow_events.laws``.
"""

from __future__ import annotations

from typing import Any

from . import laws
from .numbers import EXACT, Number, Value, decide_mode, kind_of, positive, rational_type, to_mode
from .policy import ExactPolicy, FloatPolicy

__all__ = ["ThickFlow"]


class ThickFlow:
    """Parameters of the thick-flow equations (docs/model.md §1); an immutable value.

    The model fixes the number type of every run made with it, and carries the constants the laws
    use: ``k = v_u / (v + v_u)``, ``c = v k theta_f`` (docs/model.md §2) and the number policy
    ``policy`` (docs/model.md §3.6).

    Parameters
    ----------
    v : int, Fraction or float
        Speed of the rolling grains, downhill (> 0).
    v_u : int, Fraction or float
        Speed of the uphill characteristics, at which a disturbance of the static surface climbs
        (> 0).
    theta_f : int, Fraction or float
        The repose slope (> 0).
    theta_max : int, Fraction or float, optional
        The steepest slope a static pile can stand at (>= theta_f; default theta_f). Static slopes
        in (theta_f, theta_max] are metastable: they stand until rolling grains reach them, and
        are then eroded (docs/model.md §3.7).
    exact : bool or None, optional
        ``None`` (the default) decides from the inputs: ints and Fractions give an exact model,
        any float a float model. ``True`` forces exact mode (a float is then refused), ``False``
        float mode.
    backend : {"fractions", "gmpy2"}, optional
        The rational type of exact mode. ``"gmpy2"`` (extra ``fast``) computes with
        ``gmpy2.mpq``: the same rationals, several times faster, equal to (and hashing like) the
        Fractions.

    Attributes
    ----------
    v, v_u, theta_f, theta_max : number
        The parameters, in the model's number type.
    k, c : number
        ``v_u / (v + v_u)`` and ``v k theta_f``.
    exact : bool
        True when every number of a run is a rational.
    policy : ExactPolicy or FloatPolicy
        The number policy: no tolerance in exact mode, every float allowance in float mode.

    Raises
    ------
    ValueError
        A parameter is zero, negative, NaN or infinite (the message names it and its value), or
        ``theta_max`` is below ``theta_f``.
    TypeError
        A parameter is not a number, a Fraction is mixed with a float, ``exact=True`` meets a
        float, or ``exact`` is not True, False or None.

    Examples
    --------
    >>> from fractions import Fraction
    >>> m = ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2))
    >>> m.exact, m.k, m.c
    (True, Fraction(10, 13), Fraction(3, 26))
    >>> ThickFlow(0.3, 1.0, 0.5).exact
    False
    >>> ThickFlow(Fraction(3, 10), 1, 0.5)
    Traceback (most recent call last):
    ...
    TypeError: ...
    """

    __slots__ = ("v", "v_u", "theta_f", "theta_max", "mode", "backend", "rational", "k", "c", "k_theta", "vu_theta",
                 "wall_gain", "zero", "policy")

    # the slots, for a type checker (``__init__`` sets them through ``object.__setattr__``)
    v: Value
    v_u: Value
    theta_f: Value
    mode: str
    backend: str
    rational: Any
    k: Value
    c: Value
    k_theta: Value
    vu_theta: Value
    wall_gain: Value
    zero: Value
    theta_max: Value
    policy: ExactPolicy | FloatPolicy

    def __init__(self, v: Number, v_u: Number, theta_f: Number, *, theta_max: Number | None = None,
                 exact: bool | None = None, backend: str = "fractions") -> None:
        raw = {"v": v, "v_u": v_u, "theta_f": theta_f}
        if theta_max is not None:
            raw["theta_max"] = theta_max
        for name, value in raw.items():
            kind_of(value, name)
            positive(value, name)
        if exact not in (None, True, False):
            raise TypeError(f"exact must be True, False or None (got {exact!r})")
        mode = decide_mode(raw, exact)
        rational = rational_type(backend)
        vals = {name: to_mode(value, mode, name, rational) for name, value in raw.items()}
        if "theta_max" not in vals:
            vals["theta_max"] = vals["theta_f"]
        elif vals["theta_max"] < vals["theta_f"]:
            raise ValueError(f"theta_max = {vals['theta_max']} is below theta_f = {vals['theta_f']}; a pile "
                             f"stands at least up to its repose slope: give theta_max >= theta_f, or leave it out")
        derived = laws.derived_constants(vals["v"], vals["v_u"], vals["theta_f"])
        policy = (ExactPolicy() if mode == EXACT
                  else FloatPolicy(slope=vals["theta_f"], speed=vals["v"] + vals["v_u"]))
        fields: tuple[tuple[str, Any], ...] = (
            *vals.items(), *derived.items(), ("mode", mode), ("backend", backend), ("rational", rational),
            ("zero", to_mode(0, mode, "zero", rational)), ("policy", policy))
        for name, field in fields:
            object.__setattr__(self, name, field)

    def __setattr__(self, name, value):
        raise AttributeError(f"ThickFlow is immutable; make a new one instead of setting {name}")

    @property
    def exact(self) -> bool:
        """True when every number of a run with this model is a rational (a Fraction, or an ``mpq``).

        Examples
        --------
        >>> ThickFlow(1, 1, 1).exact, ThickFlow(1.0, 1, 1).exact
        (True, False)
        """
        return self.mode == EXACT

    def number(self, value: Number, name: str) -> Value:
        """Bring a user value into this model's number type.

        Parameters
        ----------
        value : int, Fraction or float
            The value to convert.
        name : str
            Its name, for the error message.

        Returns
        -------
        number
            ``value`` as a Fraction (exact mode) or a float (float mode).

        Raises
        ------
        TypeError
            A float in exact mode (the message gives the fix), or not a number.

        Examples
        --------
        >>> from fractions import Fraction
        >>> ThickFlow(1, 1, 1).number(3, "t")
        Fraction(3, 1)
        >>> ThickFlow(1, 1, 1).number(2.5, "t")
        Traceback (most recent call last):
        ...
        TypeError: t is a float (2.5) in an exact run; pass Fraction('2.5') instead
        """
        return to_mode(value, self.mode, name, self.rational)

    def __eq__(self, other):
        if not isinstance(other, ThickFlow):
            return NotImplemented
        return ((self.v, self.v_u, self.theta_f, self.theta_max, self.mode, self.backend)
                == (other.v, other.v_u, other.theta_f, other.theta_max, other.mode, other.backend))

    def __hash__(self):
        return hash((self.v, self.v_u, self.theta_f, self.theta_max, self.mode, self.backend))

    @property
    def metastable(self) -> bool:
        """True when static slopes above theta_f can stand (``theta_max > theta_f``, docs/model.md §3.7).

        Examples
        --------
        >>> from fractions import Fraction
        >>> ThickFlow(1, 1, Fraction(1, 2)).metastable
        False
        >>> ThickFlow(1, 1, Fraction(1, 2), theta_max=Fraction(3, 5)).metastable
        True
        """
        return bool(self.theta_max > self.theta_f)

    def __repr__(self):
        more = f", theta_max={self.theta_max!r}" if self.metastable else ""
        return f"ThickFlow(v={self.v!r}, v_u={self.v_u!r}, theta_f={self.theta_f!r}{more})"

    def __reduce__(self):
        return (_rebuild, (self.v, self.v_u, self.theta_f, self.exact, self.backend,
                           self.theta_max if self.metastable else None))


def _rebuild(v, v_u, theta_f, exact, backend="fractions", theta_max=None):
    """Unpickle a ThickFlow."""
    return ThickFlow(v, v_u, theta_f, theta_max=theta_max, exact=exact, backend=backend)
