"""Exact piecewise-linear functions of one real variable, with jumps.

`PiecewiseLinear` is an immutable value type used throughout ``thickflow_events`` to represent
profiles such as the height of the static pile or the thickness of the rolling layer.

Conventions:

* **Breakpoints.** A function is given by points ``(x, y)`` or ``(x, y_left, y_right)`` with
  ``x`` strictly ascending. Between two consecutive breakpoints the function is linear, joining
  the right value of the first to the left value of the second. Left of the first breakpoint it
  is constant at that point's left value, right of the last breakpoint it is constant at that
  point's right value. With no breakpoints at all the function is a constant.
* **Jumps and evaluation.** ``y_left != y_right`` is a jump. ``f(x)`` returns the right-hand
  limit ``f(x+)`` (the function is right-continuous); ``f.left(x)`` and ``f.right(x)`` give both
  one-sided limits. Integrals ignore jumps (they have measure zero).
* **Canonical form.** At construction, breakpoints that are not needed are removed: interior
  points without a jump where the two adjacent pieces have the same slope, and end points whose
  outer piece is flat and continues the constant extension. Hence two functions that are equal
  as functions have the same stored points, compare equal and hash equal.
* **Numbers.** The class is generic over the number type. ``int`` and ``Fraction`` inputs give
  ``int``/``Fraction`` outputs, computed exactly (division of two ints yields a ``Fraction``);
  floats give floats. Exact values are never converted to float, with one deliberate exception:
  evaluating at a *float numpy array* samples the function in float64 arithmetic. A function is
  *exact* when every stored number is an int or a Fraction. Passing a float scalar to an exact
  function (as an evaluation point, integration bound or arithmetic operand), or combining an
  exact function with an inexact one, raises ``TypeError`` instead of silently losing
  exactness; use ``Fraction('2.5')``, a numpy array, or ``PiecewiseLinear.to_float``. ``bool``
  is rejected as a number, numpy integer/float scalars are converted to ``int``/``float``,
  non-finite values are rejected in the definition of a function.

Examples
--------
>>> from fractions import Fraction
>>> f = PiecewiseLinear([(0, 0), (1, 1, 3), (2, 1)])
>>> f(Fraction(1, 2)), f(1), f.left(1), f(5)
(Fraction(1, 2), 3, 1, 1)
>>> f.integral()
Fraction(5, 2)
"""

from __future__ import annotations

import math
import numbers
import operator
from bisect import bisect_left, bisect_right
from fractions import Fraction
from typing import Any, Callable, Iterable

import numpy as np

from .numbers import Value
from .surd import QuadraticSurd

__all__ = ["PiecewiseLinear"]


# ----------------------------------------------------------------------------
# number helpers
# ----------------------------------------------------------------------------

def _is_exact(v) -> bool:
    """True for an exact number: an int, a Fraction (any Rational) or a ``QuadraticSurd``."""
    return isinstance(v, (numbers.Rational, QuadraticSurd))


def _div(a, b):
    """``a / b``, exact when both are exact (an int if two ints divide evenly)."""
    if isinstance(a, numbers.Integral) and isinstance(b, numbers.Integral):
        q, r = divmod(a, b)
        return q if r == 0 else Fraction(a, b)
    return a / b


def _as_real(v, where: str):
    """Validate and normalise one coordinate given in a definition."""
    if isinstance(v, (bool, np.bool_)):
        raise TypeError(f"{where} is a bool ({v!r}); a real number is required")
    if isinstance(v, np.integer):
        return int(v)
    if isinstance(v, np.floating):
        v = float(v)
    elif not isinstance(v, (numbers.Real, QuadraticSurd)):
        raise TypeError(
            f"{where} must be a real number (int, Fraction or float), "
            f"got {type(v).__name__} {v!r}"
        )
    if not _is_exact(v) and not math.isfinite(v):
        raise ValueError(f"{where} must be finite, got {v!r}")
    return v


def _exact_float_error(value, what: str, sampling: bool = True) -> TypeError:
    """The TypeError raised when a float meets an exact function."""
    try:
        text = repr(float(value))
    except (TypeError, ValueError, OverflowError):  # pragma: no cover
        text = repr(value)
    alternative = ("or use a numpy float array for float sampling" if sampling
                   else "or convert the function with .to_float() first")
    return TypeError(
        f"this PiecewiseLinear is exact (all values are int/Fraction), so "
        f"{what} the float {text} would lose exactness; pass an exact value "
        f"such as Fraction({text!r}), {alternative}"
    )


def _canonicalise(xs, yl, yr):
    """Drop breakpoints that are neither jumps nor slope changes.

    The outer pieces have slope 0.  Slopes are compared by cross
    multiplication, so exact inputs are decided exactly.
    Runtime complexity: O(n).
    """
    n = len(xs)
    keep = []
    for i in range(n):
        if yl[i] != yr[i]:
            keep.append(i)
            continue
        if i == 0:
            ln, ld = 0, 1
        else:
            ln, ld = yl[i] - yr[i - 1], xs[i] - xs[i - 1]
        if i == n - 1:
            rn, rd = 0, 1
        else:
            rn, rd = yl[i + 1] - yr[i], xs[i + 1] - xs[i]
        if ln * rd != rn * ld:
            keep.append(i)
    if len(keep) == n:
        return xs, yl, yr
    if not keep and yl[0] != yr[-1]:  # float rounding pathology: keep all
        return xs, yl, yr
    return (tuple(xs[i] for i in keep), tuple(yl[i] for i in keep),
            tuple(yr[i] for i in keep))


# ----------------------------------------------------------------------------
# the class
# ----------------------------------------------------------------------------

class PiecewiseLinear:
    """An immutable piecewise-linear function of one real variable, jumps allowed.

    Parameters
    ----------
    points : iterable of tuple, optional
        ``(x, y)`` or ``(x, y_left, y_right)`` tuples with ``x`` strictly ascending. Left of the first
        point the function is constant at its left value, right of the last at its right value.
    constant : number, optional
        The value of a function without breakpoints (``points`` empty); must be omitted otherwise.

    Raises
    ------
    ValueError
        ``x`` not strictly ascending, a point of the wrong length, a non-finite value, or
        ``constant`` given together with points.
    TypeError
        A coordinate that is not a real number (or is a bool).

    Notes
    -----
    Runtime complexity of construction: O(n) for n points. The stored form is canonical (redundant
    breakpoints removed), so equal functions compare and hash equal.

    Examples
    --------
    >>> from fractions import Fraction
    >>> f = PiecewiseLinear([(0, 0), (2, Fraction(1, 2))])
    >>> f
    PiecewiseLinear([(0, 0), (2, Fraction(1, 2))])
    >>> f(1)
    Fraction(1, 4)
    >>> PiecewiseLinear([(0, 1), (1, 1), (2, 3)])
    PiecewiseLinear([(1, 1), (2, 3)])
    >>> PiecewiseLinear([], constant=Fraction(3, 2))
    PiecewiseLinear([], constant=Fraction(3, 2))
    """

    __slots__ = ("_xs", "_yl", "_yr", "_cl", "_cr", "_exact", "_zero",
                 "_hash", "_cum", "_farr")

    # the slots, for a type checker (``_setup`` sets them through ``object.__setattr__``)
    _xs: tuple[Any, ...]
    _yl: tuple[Any, ...]
    _yr: tuple[Any, ...]
    _cl: Any
    _cr: Any
    _exact: bool
    _zero: Any
    _hash: int | None
    _cum: Any
    _farr: Any

    # Make numpy defer to our reflected operators (``np.float64(2) * f``).
    __array_ufunc__ = None

    def __init__(self, points: Iterable[Iterable[Value]] = (), *, constant: Value | None = None) -> None:
        xs: list[Any]
        yl: list[Any]
        yr: list[Any]
        xs, yl, yr = [], [], []
        for i, p in enumerate(points):
            try:
                t = tuple(p)
            except TypeError:
                raise TypeError(
                    f"point {i} must be a tuple (x, y) or (x, y_left, y_right), "
                    f"got {p!r}") from None
            if len(t) == 2:
                x = _as_real(t[0], f"x of point {i}")
                a = b = _as_real(t[1], f"y of point {i}")
            elif len(t) == 3:
                x = _as_real(t[0], f"x of point {i}")
                a = _as_real(t[1], f"y_left of point {i}")
                b = _as_real(t[2], f"y_right of point {i}")
            else:
                raise ValueError(
                    f"point {i} has {len(t)} entries {t!r}; expected (x, y) "
                    f"or (x, y_left, y_right)")
            if xs and not xs[-1] < x:
                raise ValueError(
                    f"x must be strictly ascending: point {i} has x={x!r} "
                    f"but point {i - 1} has x={xs[-1]!r}")
            xs.append(x)
            yl.append(a)
            yr.append(b)
        if xs:
            if constant is not None:
                raise ValueError(
                    "constant is only used for a function without points; "
                    "omit it when points are given")
            self._setup(tuple(xs), tuple(yl), tuple(yr), None)
        else:
            if constant is None:
                raise ValueError(
                    "a PiecewiseLinear without points needs constant=...")
            self._setup((), (), (), _as_real(constant, "constant"))

    # -- internal construction ----------------------------------------------

    def _setup(self, xs, yl, yr, constant):
        """Canonicalise validated data and fill the slots."""
        if xs:
            cl, cr = yl[0], yr[-1]
            xs, yl, yr = _canonicalise(xs, yl, yr)
            if not xs:
                constant = cl
        if not xs:
            cl = cr = constant
        values = xs + yl + yr + (cl,)
        inexact = next((v for v in values if not _is_exact(v)), None)
        s = object.__setattr__
        s(self, "_xs", xs)
        s(self, "_yl", yl)
        s(self, "_yr", yr)
        s(self, "_cl", cl)
        s(self, "_cr", cr)
        s(self, "_exact", inexact is None)
        s(self, "_zero", (cl - cl if isinstance(cl, QuadraticSurd) else type(cl)(0)) if inexact is None
          else type(inexact)(0))
        s(self, "_hash", None)
        s(self, "_cum", None)
        s(self, "_farr", None)

    @classmethod
    def _from_raw(cls, xs: Iterable[Any], yl: Iterable[Any], yr: Iterable[Any], constant: Any) -> PiecewiseLinear:
        """Build from already validated tuples (canonicalises, no checks)."""
        obj = cls.__new__(cls)
        obj._setup(tuple(xs), tuple(yl), tuple(yr), constant)
        return obj

    def __reduce__(self):
        """Pickle support (the immutable slots cannot be restored by setattr)."""
        return (type(self)._from_raw, (self._xs, self._yl, self._yr, self._cl))

    # -- immutability -------------------------------------------------------

    def __setattr__(self, name, value):
        """Always raises AttributeError: instances are immutable."""
        raise AttributeError(f"PiecewiseLinear is immutable (cannot set {name!r})")

    def __delattr__(self, name):
        """Always raises AttributeError: instances are immutable."""
        raise AttributeError(f"PiecewiseLinear is immutable (cannot delete {name!r})")

    # -- properties ---------------------------------------------------------

    @property
    def points(self) -> tuple[tuple[Value, Value, Value], ...]:
        """The canonical breakpoints.

        Returns
        -------
        tuple of tuple
            ``(x, y_left, y_right)`` for each breakpoint, x ascending.

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1, 2)]).points
        ((0, 0, 0), (1, 1, 2))
        """
        return tuple(zip(self._xs, self._yl, self._yr))

    @property
    def breakpoints(self) -> tuple[Value, ...]:
        """The x coordinates of the canonical breakpoints.

        Returns
        -------
        tuple
            The breakpoints' x, ascending (empty for a constant).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1), (2, 2), (3, 0)]).breakpoints
        (0, 2, 3)
        """
        return self._xs

    @property
    def jumps(self) -> tuple[Value, ...]:
        """The breakpoints where the left and right values differ.

        Returns
        -------
        tuple
            The x of every jump, ascending.

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1, 2), (3, 0)]).jumps
        (1,)
        """
        return tuple(x for x, a, b in zip(self._xs, self._yl, self._yr) if a != b)

    @property
    def constant_left(self) -> Value:
        """The constant value of the function left of all breakpoints.

        Examples
        --------
        >>> PiecewiseLinear([(0, 2), (1, 0)]).constant_left
        2
        """
        return self._cl

    @property
    def constant_right(self) -> Value:
        """The constant value of the function right of all breakpoints.

        Examples
        --------
        >>> PiecewiseLinear([(0, 2), (1, 0)]).constant_right
        0
        """
        return self._cr

    @property
    def is_exact(self) -> bool:
        """True if every stored number is an int or a Fraction.

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1)]).is_exact, PiecewiseLinear([(0, 0.0), (1, 1)]).is_exact
        (True, False)
        """
        return self._exact

    # -- scalar argument handling -------------------------------------------

    def _scalar(self, x, what="evaluating it at"):
        """Validate a scalar argument; reject floats for exact functions."""
        kind = type(x)
        if kind is float:                   # the common types first, by their exact type
            if self._exact:
                raise _exact_float_error(x, what)
            return x
        if kind is Fraction or kind is int:
            return x
        if isinstance(x, (bool, np.bool_)):
            raise TypeError(f"expected a real number, got the bool {x!r}")
        if isinstance(x, np.integer):
            return int(x)
        if isinstance(x, np.floating):
            x = float(x)
        elif not isinstance(x, (numbers.Real, QuadraticSurd)):
            raise TypeError(
                f"expected a real number or a numpy array, got "
                f"{type(x).__name__} {x!r}")
        if self._exact and not _is_exact(x):
            raise _exact_float_error(x, what)
        return x

    def _interp(self, k, x):
        """Value at ``x`` strictly inside the piece ``k`` (xs[k] < x < xs[k+1])."""
        x0 = self._xs[k]
        y0 = self._yr[k]
        return y0 + _div((self._yl[k + 1] - y0) * (x - x0), self._xs[k + 1] - x0)

    def _right_raw(self, x):
        """Right limit at a validated scalar ``x``."""
        xs = self._xs
        i = bisect_right(xs, x)
        if i == 0:
            return self._cl
        if i == len(xs):
            return self._cr
        if x == xs[i - 1]:
            return self._yr[i - 1]
        return self._interp(i - 1, x)

    def _left_raw(self, x):
        """Left limit at a validated scalar ``x``."""
        xs = self._xs
        i = bisect_left(xs, x)
        if i == 0:
            return self._cl
        if i == len(xs):
            return self._cr
        if x == xs[i]:
            return self._yl[i]
        return self._interp(i - 1, x)

    # -- evaluation ---------------------------------------------------------

    def __call__(self, x: Value | np.ndarray) -> Any:
        """Evaluate at ``x``, taking the right-hand limit ``f(x+)`` at jumps.

        Parameters
        ----------
        x : int, Fraction, float or numpy.ndarray
            Where to evaluate. A float scalar is allowed only for an inexact function. A numpy array of
            ints or floats is sampled in float64; an object array (of Fractions, say) exactly.

        Returns
        -------
        number or numpy.ndarray
            A scalar for a scalar (exact for exact inputs); an array of the shape of ``x`` otherwise.

        Raises
        ------
        TypeError
            A float scalar at an exact function, or an argument that is not a number or array.

        Notes
        -----
        Runtime complexity: O(log n) for a scalar, O(m log n) for m samples.

        Examples
        --------
        >>> from fractions import Fraction
        >>> f = PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0)])
        >>> f(Fraction(1, 3)), f(1), f(2)
        (Fraction(1, 3), 3, Fraction(3, 2))
        >>> f(np.array([0.5, 1.0, 2.0]))
        array([0.5, 3. , 1.5])
        >>> f(2.0)
        Traceback (most recent call last):
        ...
        TypeError: this PiecewiseLinear is exact (all values are int/Fraction), so evaluating it at the float 2.0 would lose exactness; pass an exact value such as Fraction('2.0'), or use a numpy float array for float sampling
        """
        if isinstance(x, np.ndarray):
            return self._call_array(x)
        x = self._scalar(x)
        if x != x:  # NaN (only possible for inexact functions)
            return x
        return self._right_raw(x)

    def _float_arrays(self):
        """float64 copies of the breakpoint data (cached)."""
        farr = self._farr
        if farr is None:
            farr = tuple(np.array([float(v) for v in seq], dtype=np.float64)
                         for seq in (self._xs, self._yl, self._yr))
            for a in farr:
                a.flags.writeable = False
            object.__setattr__(self, "_farr", farr)
        return farr

    def _call_array(self, x):
        """Vectorised evaluation (right limits) of a numpy array."""
        kind = x.dtype.kind
        if kind == "O":
            out = np.empty(x.shape, dtype=object)
            for idx, v in np.ndenumerate(x):
                out[idx] = self(v)
            return out
        if kind not in "iuf":
            raise TypeError(
                f"cannot evaluate a PiecewiseLinear on an array of dtype {x.dtype}")
        xf = x.astype(np.float64, copy=False)
        n = len(self._xs)
        if n == 0:
            return np.full(xf.shape, float(self._cl), dtype=np.float64)
        xs, yl, yr = self._float_arrays()
        idx = np.searchsorted(xs, xf, side="right")
        if n == 1:
            out = np.where(idx == 0, yl[0], yr[0])
        else:
            k = np.clip(idx - 1, 0, n - 2)
            x0 = xs[k]
            y0 = yr[k]
            with np.errstate(all="ignore"):
                out = y0 + (yl[k + 1] - y0) * (xf - x0) / (xs[k + 1] - x0)
            out = np.where(idx == 0, yl[0], out)
            out = np.where(idx == n, yr[-1], out)
        out = np.where(np.isnan(xf), np.nan, out)
        return np.asarray(out, dtype=np.float64)

    def left(self, x: Value) -> Value:
        """The left-hand limit ``f(x-)``.

        Parameters
        ----------
        x : int, Fraction or float
            A scalar (a float only for an inexact function).

        Returns
        -------
        number
            The limit of f from the left at x.

        Raises
        ------
        TypeError
            A float at an exact function.

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0)]).left(1)
        1
        """
        x = self._scalar(x)
        if x != x:
            return x
        return self._left_raw(x)

    def right(self, x: Value) -> Value:
        """The right-hand limit ``f(x+)``, the same as ``f(x)``.

        Parameters
        ----------
        x : int, Fraction or float
            A scalar (a float only for an inexact function).

        Returns
        -------
        number
            The limit of f from the right at x.

        Raises
        ------
        TypeError
            A float at an exact function.

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0)]).right(1)
        3
        """
        x = self._scalar(x)
        if x != x:
            return x
        return self._right_raw(x)

    def slope(self, x: Value, side: str = "right") -> Value:
        """The slope of the piece at ``x``.

        Parameters
        ----------
        x : int, Fraction or float
            A scalar (a float only for an inexact function).
        side : {"right", "left"}, optional
            The right derivative (default) or the left one, which differ at a breakpoint.

        Returns
        -------
        number
            The slope there; 0 outside the breakpoints.

        Raises
        ------
        ValueError
            ``side`` is neither "left" nor "right".
        TypeError
            A float at an exact function.

        Notes
        -----
        Runtime complexity: O(log n).

        Examples
        --------
        >>> f = PiecewiseLinear([(0, 0), (2, 1), (3, 0)])
        >>> f.slope(2), f.slope(2, side="left"), f.slope(-1)
        (-1, Fraction(1, 2), 0)
        """
        if side == "right":
            search = bisect_right
        elif side == "left":
            search = bisect_left
        else:
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        x = self._scalar(x)
        if x != x:
            return x
        xs = self._xs
        i = search(xs, x)
        if i == 0 or i == len(xs):
            return self._zero
        return _div(self._yl[i] - self._yr[i - 1], xs[i] - xs[i - 1])

    def slopes(self) -> tuple[Value, ...]:
        """The slopes of the finite pieces between consecutive breakpoints.

        Returns
        -------
        tuple
            n - 1 slopes for n breakpoints (the outer pieces, of slope 0, are not included).

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (2, 1), (3, 0)]).slopes()
        (Fraction(1, 2), -1)
        """
        xs, yl, yr = self._xs, self._yl, self._yr
        return tuple(_div(yl[k + 1] - yr[k], xs[k + 1] - xs[k])
                     for k in range(len(xs) - 1))

    # -- integration --------------------------------------------------------

    def _cumulative(self):
        """Integrals from the first breakpoint to each breakpoint (cached)."""
        cum = self._cum
        if cum is None:
            xs, yl, yr = self._xs, self._yl, self._yr
            acc = self._zero
            cum = [acc]
            for k in range(len(xs) - 1):
                acc = acc + _div((xs[k + 1] - xs[k]) * (yr[k] + yl[k + 1]), 2)
                cum.append(acc)
            cum = tuple(cum)
            object.__setattr__(self, "_cum", cum)
        return cum

    def _antiderivative(self, x):
        """Integral from the first breakpoint to ``x`` (n >= 1)."""
        xs = self._xs
        if x <= xs[0]:
            return self._cl * (x - xs[0])
        cum = self._cumulative()
        if x >= xs[-1]:
            return cum[-1] + self._cr * (x - xs[-1])
        k = bisect_right(xs, x) - 1
        x0 = xs[k]
        if x == x0:
            return cum[k]
        return cum[k] + _div((x - x0) * (self._yr[k] + self._interp(k, x)), 2)

    def integral(self, a: Value | None = None, b: Value | None = None) -> Value:
        """The exact integral of the function from ``a`` to ``b``.

        Parameters
        ----------
        a, b : number, optional
            The bounds. They default to the first and last canonical breakpoint (those of
            ``breakpoints``). For a function without breakpoints, omitting both gives 0 and omitting only
            one is an error. ``a > b`` gives the negative. Jumps do not contribute.

        Returns
        -------
        number
            The integral, exact for an exact function.

        Raises
        ------
        ValueError
            Only one bound given for a function without breakpoints.
        TypeError
            A float bound for an exact function.

        Notes
        -----
        Runtime complexity: O(log n) after an O(n) first call (the cumulative integrals are cached).

        Examples
        --------
        >>> from fractions import Fraction
        >>> f = PiecewiseLinear([(0, 0), (1, 1, 3), (3, 0)])
        >>> f.integral(), f.integral(Fraction(1, 2), 2), f.integral(3, 0)
        (Fraction(7, 2), Fraction(21, 8), Fraction(-7, 2))
        """
        xs = self._xs
        if not xs:
            if a is None and b is None:
                return self._zero
            if a is None or b is None:
                raise ValueError(
                    "a function without breakpoints has no default integration "
                    "bound; give both a and b")
            a = self._scalar(a, "integrating it up to")
            b = self._scalar(b, "integrating it up to")
            return self._cl * (b - a)
        a = xs[0] if a is None else self._scalar(a, "integrating it up to")
        b = xs[-1] if b is None else self._scalar(b, "integrating it up to")
        if a != a:
            return a
        if b != b:
            return b
        if a == b:
            return self._zero
        return self._antiderivative(b) - self._antiderivative(a)

    # -- extrema ------------------------------------------------------------

    def min(self) -> Value:
        """The infimum over the real line.

        Returns
        -------
        number
            The smallest of the one-sided values at the breakpoints and of the constant extensions.

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1, -2), (3, 0)]).min()
        -2
        """
        if not self._xs:
            return self._cl
        return min(min(self._yl), min(self._yr))

    def max(self) -> Value:
        """The supremum over the real line.

        Returns
        -------
        number
            The largest of the one-sided values at the breakpoints and of the constant extensions.

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (1, 1, -2), (3, 0)]).max()
        1
        """
        if not self._xs:
            return self._cl
        return max(max(self._yl), max(self._yr))

    # -- conversion ---------------------------------------------------------

    def to_float(self) -> PiecewiseLinear:
        """A copy of the function with every number converted to float.

        Returns
        -------
        PiecewiseLinear
            An inexact function, for plotting or for combining with float data.

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (2, 1)]).to_float()
        PiecewiseLinear([(0.0, 0.0), (2.0, 1.0)])
        """
        return type(self)._from_raw(
            tuple(float(v) for v in self._xs),
            tuple(float(v) for v in self._yl),
            tuple(float(v) for v in self._yr),
            float(self._cl))

    # -- arithmetic ---------------------------------------------------------

    def _coerce_scalar(self, c):
        """Validate a scalar operand; NotImplemented if it is not a number."""
        if isinstance(c, (bool, np.bool_)):
            raise TypeError(f"cannot combine a PiecewiseLinear with the bool {c!r}")
        if isinstance(c, np.integer):
            return int(c)
        if isinstance(c, np.floating):
            c = float(c)
        elif not isinstance(c, (numbers.Real, QuadraticSurd)):
            return NotImplemented
        if self._exact and not _is_exact(c):
            raise _exact_float_error(c, "combining it with", sampling=False)
        return c

    def _map(self, fn: Callable[[Any], Any]) -> PiecewiseLinear:
        """Apply ``fn`` to every value (x unchanged). Runtime complexity: O(n)."""
        return type(self)._from_raw(
            self._xs, tuple(map(fn, self._yl)), tuple(map(fn, self._yr)),
            fn(self._cl))

    def _combine(self, other: PiecewiseLinear, op: Callable[[Any, Any], Any]) -> PiecewiseLinear:
        """Pointwise ``op`` of two functions on the merged breakpoints.

        Runtime complexity: O((n + m) log(n + m)).
        """
        if self._exact != other._exact:
            raise TypeError(
                "cannot combine an exact PiecewiseLinear with an inexact (float) "
                "one; make both exact, or convert with .to_float()")
        xs = sorted(set(self._xs).union(other._xs))
        yl = tuple(op(self._left_raw(x), other._left_raw(x)) for x in xs)
        yr = tuple(op(self._right_raw(x), other._right_raw(x)) for x in xs)
        return type(self)._from_raw(xs, yl, yr, op(self._cl, other._cl))

    def __add__(self, other: PiecewiseLinear | Value) -> PiecewiseLinear:
        """``f + g`` pointwise, or ``f + c`` for a scalar ``c``.

        Parameters
        ----------
        other : PiecewiseLinear or number
            The function or the constant to add.

        Returns
        -------
        PiecewiseLinear
            The sum, on the union of the breakpoints.

        Raises
        ------
        TypeError
            An exact function combined with an inexact one, or with a float.

        Notes
        -----
        Runtime complexity: O((n + m) log(n + m)) for two functions, O(n) for a scalar.

        Examples
        --------
        >>> f = PiecewiseLinear([(0, 0), (2, 2)])
        >>> f + PiecewiseLinear([(1, 0), (2, -1)])
        PiecewiseLinear([(0, 0), (1, 1)])
        >>> f + 1
        PiecewiseLinear([(0, 1), (2, 3)])
        """
        if isinstance(other, PiecewiseLinear):
            return self._combine(other, operator.add)
        c = self._coerce_scalar(other)
        if c is NotImplemented:
            return NotImplemented
        return self._map(lambda y: y + c)

    def __radd__(self, other):
        """``c + f`` for a scalar ``c``. Runtime complexity: O(n)."""
        c = self._coerce_scalar(other)
        if c is NotImplemented:
            return NotImplemented
        return self._map(lambda y: c + y)

    def __sub__(self, other: PiecewiseLinear | Value) -> PiecewiseLinear:
        """``f - g`` pointwise, or ``f - c`` for a scalar ``c``.

        Parameters
        ----------
        other : PiecewiseLinear or number
            The function or the constant to subtract.

        Returns
        -------
        PiecewiseLinear
            The difference, on the union of the breakpoints.

        Raises
        ------
        TypeError
            An exact function combined with an inexact one, or with a float.

        Notes
        -----
        Runtime complexity: O((n + m) log(n + m)) for two functions, O(n) for a scalar.

        Examples
        --------
        >>> PiecewiseLinear([(0, 0), (2, 2)]) - PiecewiseLinear([(0, 0), (2, 2)])
        PiecewiseLinear([], constant=0)
        """
        if isinstance(other, PiecewiseLinear):
            return self._combine(other, operator.sub)
        c = self._coerce_scalar(other)
        if c is NotImplemented:
            return NotImplemented
        return self._map(lambda y: y - c)

    def __rsub__(self, other):
        """``c - f`` for a scalar ``c``. Runtime complexity: O(n)."""
        c = self._coerce_scalar(other)
        if c is NotImplemented:
            return NotImplemented
        return self._map(lambda y: c - y)

    def __neg__(self):
        """``-f``. Runtime complexity: O(n)."""
        return self._map(operator.neg)

    def __pos__(self):
        """``+f`` (the function itself)."""
        return self

    def __mul__(self, other: Value) -> PiecewiseLinear:
        """``f * a`` for a scalar ``a`` (``a * f`` is the same).

        Parameters
        ----------
        other : number
            The factor. The product of two functions is not piecewise linear and is not defined.

        Returns
        -------
        PiecewiseLinear
            Every value multiplied by ``a``.

        Raises
        ------
        TypeError
            A float factor for an exact function.

        Notes
        -----
        Runtime complexity: O(n).

        Examples
        --------
        >>> from fractions import Fraction
        >>> g = PiecewiseLinear([(0, 0), (1, 3)]) * Fraction(1, 2)
        >>> g(1), g.slope(0)
        (Fraction(3, 2), Fraction(3, 2))
        >>> 2 * PiecewiseLinear([(0, 0), (1, 1)])
        PiecewiseLinear([(0, 0), (1, 2)])
        """
        if isinstance(other, PiecewiseLinear):
            return NotImplemented  # the product is not piecewise linear
        c = self._coerce_scalar(other)
        if c is NotImplemented:
            return NotImplemented
        return self._map(lambda y: y * c)

    def __rmul__(self, other):
        """``a * f`` for a scalar ``a``. Runtime complexity: O(n)."""
        c = self._coerce_scalar(other)
        if c is NotImplemented:
            return NotImplemented
        return self._map(lambda y: c * y)

    # -- comparison, hashing, display ---------------------------------------

    def __eq__(self, other):
        """Semantic equality (canonical forms agree). Runtime complexity: O(n)."""
        if not isinstance(other, PiecewiseLinear):
            return NotImplemented
        return (self._xs == other._xs and self._yl == other._yl
                and self._yr == other._yr and self._cl == other._cl)

    def __hash__(self):
        """Hash consistent with ``==``. Runtime complexity: O(n), then cached."""
        h = self._hash
        if h is None:
            h = hash((PiecewiseLinear, self._xs, self._yl, self._yr, self._cl))
            object.__setattr__(self, "_hash", h)
        return h

    def __repr__(self):
        """An eval-able representation; 2-tuples where there is no jump. Runtime complexity: O(n)."""
        if not self._xs:
            return f"{type(self).__name__}([], constant={self._cl!r})"
        parts = []
        for x, a, b in zip(self._xs, self._yl, self._yr):
            parts.append(f"({x!r}, {a!r})" if a == b else f"({x!r}, {a!r}, {b!r})")
        return f"{type(self).__name__}([{', '.join(parts)}])"
