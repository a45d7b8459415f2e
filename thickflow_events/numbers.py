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

import contextlib
import math
import numbers as _abc
import sys
from decimal import Decimal
from fractions import Fraction
from typing import Any, Iterator, Union

__all__ = ["Number", "Value", "EXACT", "FLOAT", "kind_of", "decide_mode", "to_mode", "positive", "nonnegative", "square_root", "unlimited_digits", "text"]

EXACT = "exact"
FLOAT = "float"

Number = Union[int, float, Fraction, Decimal, _abc.Rational]
"""A number a user passes in: an int, a Fraction (or any rational, such as ``gmpy2.mpq``), a
Decimal, or a float. The run's model converts it (``ThickFlow.number``)."""

Value = Any
"""A number of a run, as the engine returns it: a Fraction (or ``gmpy2.mpq``) in an exact run,
or a ``thickflow_events.surd.QuadraticSurd`` once a law needs a square root; a float in a float
run. It is ``Any`` to a type checker, since these types share no common static type."""


def kind_of(value: object, name: str) -> str:
    """Classify a user value as exact or float.

    Parameters
    ----------
    value : object
        The value given by the user.
    name : str
        Its name, for the error message.

    Returns
    -------
    str
        ``EXACT`` for an int, a Fraction (any ``numbers.Rational``) or a Decimal, ``FLOAT`` for a
        float (any other ``numbers.Real``).

    Raises
    ------
    TypeError
        A bool, a string (the message suggests ``Fraction('...')``), or anything else that is not a
        real number.

    Examples
    --------
    >>> kind_of(Fraction(1, 3), "v"), kind_of(2, "v"), kind_of(0.5, "v")
    ('exact', 'exact', 'float')
    >>> kind_of("1/3", "v")
    Traceback (most recent call last):
    ...
    TypeError: v must be a number, not a string (got '1/3'); write Fraction('1/3') for an exact value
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


def decide_mode(named_values: dict[str, Any], exact: bool | None = None) -> str:
    """Decide a run's mode from its parameters.

    Parameters
    ----------
    named_values : dict
        The parameters by name (``{"v": ..., "v_u": ..., "theta_f": ...}``).
    exact : bool or None, optional
        ``None`` infers the mode: any float gives ``FLOAT``, otherwise ``EXACT``. ``True`` demands
        exact inputs; ``False`` gives ``FLOAT`` whatever the inputs.

    Returns
    -------
    str
        ``EXACT`` or ``FLOAT``.

    Raises
    ------
    TypeError
        A float with ``exact=True``; a Fraction next to a float with ``exact=None`` (almost always a
        slip, since ``Fraction + float`` silently gives a float); a value that is not a number.

    Examples
    --------
    >>> decide_mode({"v": 1, "v_u": Fraction(1, 2)}), decide_mode({"v": 1, "v_u": 0.5})
    ('exact', 'float')
    >>> decide_mode({"v": Fraction(3, 10)}, exact=False)
    'float'
    >>> decide_mode({"v": Fraction(3, 10), "v_u": 1.0})
    Traceback (most recent call last):
    ...
    TypeError: v_u is a float (1.0) but v is exact (Fraction(3, 10)); ...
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


def rational_type(backend: str | None) -> Any:
    """The exact number type of a backend.

    Parameters
    ----------
    backend : {"fractions", "gmpy2"} or None
        ``"fractions"`` (or ``None``) for ``fractions.Fraction``; ``"gmpy2"`` for ``gmpy2.mpq``.

    Returns
    -------
    type
        The rational type exact runs compute with.

    Raises
    ------
    ImportError
        ``"gmpy2"`` without gmpy2 installed (the message says how to install it).
    ValueError
        Any other backend name.

    Examples
    --------
    >>> rational_type("fractions")
    <class 'fractions.Fraction'>
    >>> rational_type("decimal")
    Traceback (most recent call last):
    ...
    ValueError: backend must be 'fractions' or 'gmpy2' (got 'decimal')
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


def to_mode(value: Number, mode: str, name: str, rational: Any = Fraction) -> Value:
    """Convert a user value into a run's number type.

    Parameters
    ----------
    value : int, Fraction, Decimal or float
        The value given by the user.
    mode : str
        ``EXACT`` or ``FLOAT``.
    name : str
        Its name, for the error message.
    rational : type, optional
        The rational type of exact mode (``Fraction``, or ``gmpy2.mpq``).

    Returns
    -------
    number
        ``value`` as a ``rational`` in exact mode, as a float in float mode.

    Raises
    ------
    TypeError
        A float in exact mode (the message names the argument and gives the fix), or a value that is
        not a number.

    Examples
    --------
    >>> to_mode(3, EXACT, "t")
    Fraction(3, 1)
    >>> to_mode(Fraction(1, 2), FLOAT, "t")
    0.5
    >>> to_mode(2.5, EXACT, "t")
    Traceback (most recent call last):
    ...
    TypeError: t is a float (2.5) in an exact run; pass Fraction('2.5') instead

    An exact number a + b sqrt(d) that a run gave (an event's time or place, in a run whose laws
    needed a square root) is passed back as it is in exact mode, and as its float in float mode.
    """
    from .surd import QuadraticSurd              # (here: surd.py imports errors.py, which imports this)
    if isinstance(value, QuadraticSurd):
        return value if mode == EXACT else float(value)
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
        return rational(value) if rational is Fraction else rational(int(value.numerator),   # type: ignore[union-attr]
                                                                     int(value.denominator))  # type: ignore[union-attr]
    return float(value)


def _check_finite(value, name: str) -> None:
    """Raise ValueError for a float that is NaN or infinite."""
    if isinstance(value, float) and (math.isnan(value) or math.isinf(value)):
        raise ValueError(f"{name} must be a finite number (got {value!r})")


def positive(value: Value, name: str) -> None:
    """Check that a value is a finite number > 0.

    Parameters
    ----------
    value : number
        The value to check.
    name : str
        Its name, for the error message.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        ``value`` is NaN, infinite, zero or negative (the message names it and its value).

    Examples
    --------
    >>> positive(Fraction(1, 2), "theta_f")
    >>> positive(-0.5, "theta_f")
    Traceback (most recent call last):
    ...
    ValueError: theta_f must be a positive number (got -0.5)
    """
    _check_finite(value, name)
    if not value > 0:
        raise ValueError(f"{name} must be a positive number (got {value!r})")


def nonnegative(value: Value, name: str) -> None:
    """Check that a value is a finite number >= 0.

    Parameters
    ----------
    value : number
        The value to check.
    name : str
        Its name, for the error message.

    Returns
    -------
    None

    Raises
    ------
    ValueError
        ``value`` is NaN, infinite or negative.

    Examples
    --------
    >>> nonnegative(0, "r0")
    >>> nonnegative(-1, "r0")
    Traceback (most recent call last):
    ...
    ValueError: r0 must be a number >= 0 (got -1)
    """
    _check_finite(value, name)
    if not value >= 0:
        raise ValueError(f"{name} must be a number >= 0 (got {value!r})")


def square_root(value: Value) -> Value | None:
    """The square root of ``value >= 0`` in its own number type, or None when it has none there.

    Parameters
    ----------
    value : float or exact rational
        The number, >= 0.

    Returns
    -------
    float, exact rational or None
        A float gives ``math.sqrt``; an exact rational (Fraction or gmpy2.mpq) gives its exact root
        when its numerator and denominator are perfect squares, and None otherwise (the root is
        irrational: ``thickflow_events.surd.QuadraticSurd`` is the number an exact run uses then).

    Raises
    ------
    ValueError
        ``value`` is negative.

    Examples
    --------
    >>> square_root(Fraction(9, 4)), square_root(Fraction(2)), square_root(2.25)
    (Fraction(3, 2), None, 1.5)
    """
    if value < 0:
        raise ValueError(f"square_root needs a value >= 0 (got {value!r})")
    if isinstance(value, float):
        return math.sqrt(value)
    num, den = int(value.numerator), int(value.denominator)
    a, b = math.isqrt(num), math.isqrt(den)
    if a * a != num or b * b != den:
        return None
    return type(value)(a, b)


@contextlib.contextmanager
def unlimited_digits() -> Iterator[None]:
    """Within this block ints of any length convert to and from text.

    An exact run's numbers can outgrow the 4300 digits Python converts by default; checkpoints and
    messages must still write and read them in full. The previous limit comes back on leaving.

    Returns
    -------
    contextlib.AbstractContextManager
        A context manager.

    Examples
    --------
    >>> with unlimited_digits():
    ...     len(str(10 ** 5000))
    5001
    """
    get = getattr(sys, "get_int_max_str_digits", None)
    if get is None:                                       # before Python 3.11: no limit
        yield
        return
    old = get()
    sys.set_int_max_str_digits(0)
    try:
        yield
    finally:
        sys.set_int_max_str_digits(old)


def text(value: object) -> str:
    """``str(value)``, in full however many digits an exact number has.

    Parameters
    ----------
    value : object
        Any value; an exact number is written in full.

    Returns
    -------
    str
        The text.

    Examples
    --------
    >>> text(Fraction(10**5000 + 1, 3))[-6:]
    '0001/3'
    """
    try:
        return str(value)
    except ValueError:
        with unlimited_digits():
            return str(value)
