"""The arithmetic policy: one number type per run, decided once from the inputs.

- ints and Fractions in: exact mode. Every time, position, slope and profile value is a
  ``fractions.Fraction``.
- floats in: float mode. Everything is a Python float.
- Mixing an exact Fraction with a float in the parameters is refused: it is almost always a slip,
  and ``Fraction + float`` silently returns a float.
- In exact mode a float that reaches the simulation (a time, a place, a parameter) raises
  ``TypeError`` whose message names the argument and suggests ``Fraction('2.5')``.

Zeros and ones are derived from the mode, never written as ``0.0``.
"""

from __future__ import annotations

import math
import numbers as _abc
from decimal import Decimal
from fractions import Fraction

__all__ = ["EXACT", "FLOAT", "kind_of", "decide_mode", "to_mode", "positive", "nonnegative"]

EXACT = "exact"
FLOAT = "float"


def kind_of(value, name: str) -> str:
    """Classify a user value as EXACT or FLOAT; raise TypeError for anything that is not a real number.

    >>> kind_of(Fraction(1, 3), "v"), kind_of(2, "v"), kind_of(0.5, "v")
    ('exact', 'exact', 'float')
    """
    if isinstance(value, bool):
        raise TypeError(f"{name} must be a real number, not a bool (got {value!r})")
    if isinstance(value, (int, Fraction, _abc.Rational, Decimal)):
        return EXACT
    if isinstance(value, (float, _abc.Real)):
        return FLOAT
    if isinstance(value, str):
        raise TypeError(
            f"{name} must be a number, not a string (got {value!r}); "
            f"write Fraction({value!r}) for an exact value"
        )
    raise TypeError(f"{name} must be a real number (got {value!r} of type {type(value).__name__})")


def _float_fix(value) -> str:
    """The exact value to pass instead of a float: ``Fraction('2.5')``; for NaN or an infinity,
    which no rational equals, a finite value."""
    if isinstance(value, float) and not math.isfinite(value):
        return "a finite int or Fraction (no rational is nan or infinite)"
    return f"Fraction({repr(str(value))})"


def decide_mode(named_values: dict, exact: bool | None = None) -> str:
    """Decide the run's mode from its parameters.

    ``exact=None`` infers it: any float gives FLOAT, otherwise EXACT; an exact Fraction next to a
    float is refused. ``exact=True`` demands exact inputs; ``exact=False`` converts to floats.
    """
    kinds = {name: kind_of(val, name) for name, val in named_values.items()}
    floats = [n for n, k in kinds.items() if k == FLOAT]
    if exact is False:
        return FLOAT
    if exact is True:
        if floats:
            n = floats[0]
            raise TypeError(
                f"{n} is a float ({named_values[n]!r}) but an exact run was asked for; "
                f"pass {_float_fix(named_values[n])} instead"
            )
        return EXACT
    if not floats:
        return EXACT
    fractions_ = [n for n, v in named_values.items() if isinstance(v, (Fraction, Decimal))]
    if fractions_:
        n, f = fractions_[0], floats[0]
        raise TypeError(
            f"{f} is a float ({named_values[f]!r}) but {n} is exact ({named_values[n]!r}); pass every "
            f"parameter as an exact number (e.g. {f}={_float_fix(named_values[f])}) or every one as a "
            f"float, or choose with exact=True/False"
        )
    return FLOAT


def rational_type(backend: str | None):
    """The exact number type of a backend: ``fractions.Fraction``, or ``gmpy2.mpq`` for 'gmpy2'.

    >>> rational_type("fractions")
    <class 'fractions.Fraction'>
    """
    if backend in (None, "fractions"):
        return Fraction
    if backend == "gmpy2":
        try:
            import gmpy2
        except ImportError:
            raise ImportError("backend='gmpy2' needs gmpy2: pip install 'thickflow_events[fast]'") from None
        return gmpy2.mpq
    raise ValueError(f"backend must be 'fractions' or 'gmpy2' (got {backend!r})")


def to_mode(value, mode: str, name: str, rational=Fraction):
    """Convert a user value into the run's number type, or refuse a float in an exact run.

    >>> to_mode(3, EXACT, "t")
    Fraction(3, 1)
    >>> to_mode(2.5, EXACT, "t")
    Traceback (most recent call last):
    ...
    TypeError: t is a float (2.5) in an exact run; pass Fraction('2.5') instead
    """
    kind = kind_of(value, name)
    if mode == EXACT:
        if kind == FLOAT:
            raise TypeError(
                f"{name} is a float ({value!r}) in an exact run; pass {_float_fix(value)} instead"
            )
        if type(value) is rational:
            return value
        if isinstance(value, _abc.Integral):
            return rational(int(value))
        if isinstance(value, Decimal):
            value = Fraction(value)
        return rational(value) if rational is Fraction else rational(int(value.numerator), int(value.denominator))
    return float(value)


def _check_finite(value, name: str) -> None:
    if isinstance(value, float) and (math.isnan(value) or math.isinf(value)):
        raise ValueError(f"{name} must be a finite number (got {value!r})")


def positive(value, name: str) -> None:
    """Raise ValueError unless value is a finite number > 0.

    >>> positive(-0.5, "theta_f")
    Traceback (most recent call last):
    ...
    ValueError: theta_f must be a positive number (got -0.5)
    """
    _check_finite(value, name)
    if not value > 0:
        raise ValueError(f"{name} must be a positive number (got {value!r})")


def nonnegative(value, name: str) -> None:
    """Raise ValueError unless value is a finite number >= 0."""
    _check_finite(value, name)
    if not value >= 0:
        raise ValueError(f"{name} must be a number >= 0 (got {value!r})")
