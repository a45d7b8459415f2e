"""Exact numbers of one quadratic field: ``a + b sqrt(d)`` with a, b rational and d a fixed non-square.

An exact run whose laws need one square root (the speed of a zone born by a ramp from 0, docs/model.md
§3.3) stays exact: every later law is rational in its inputs, so every number of the run lies in
Q(sqrt(d)). ``QuadraticSurd`` is that number. Its arithmetic and comparisons are exact (the sign
of ``a + b sqrt(d)`` is decided from ``a^2`` against ``b^2 d``), a result whose surd part vanishes
is the plain rational, and mixing two different fields raises ``UnsupportedRegimeError``: a run
that would need a second, independent root is refused, and float mode is the way on.

>>> from fractions import Fraction as F
>>> x = QuadraticSurd(F(1), F(1), F(2))           # 1 + sqrt(2)
>>> x * x                                         # 3 + 2 sqrt(2)
QuadraticSurd('3', '2', '2')
>>> (x - 1) * (x - 1), x > F(24, 10), x < F(25, 10)
(Fraction(2, 1), True, True)
"""

from __future__ import annotations

import math
import re
from fractions import Fraction
from typing import Any, Callable

from .errors import UnsupportedRegimeError

__all__ = ["QuadraticSurd"]

_SMALL_PRIMES = [p for p in range(2, 1000) if all(p % q for q in range(2, int(p ** 0.5) + 1))]

_TEXT = re.compile(r"^\s*(\S+)\s*([+-])\s*(\S+)\*sqrt\((\S+)\)\s*$")

#: The sign of ``(a - c) + (b - e) sqrt(d)`` is first read off floats: each of a, c, b, e and d
#: converts with a relative error of at most 2^-52, sqrt(d) of 2^-51, and each subtraction, product
#: and sum adds at most 2^-53 of its result, so the float sum lies within 8 * 2^-52 (< 2e-15) of
#: the sum of its terms' sizes from the exact value. A sum farther than ``SIGN_MARGIN`` of those
#: sizes from 0 has the exact sign; nearer, the sign is decided in integers. The margin is 50
#: times that error. It is no tolerance: the order it gives is the exact one, in every mode.
SIGN_MARGIN = 1e-13
#: floats of a part in this range (or exactly 0) keep that relative error: no overflow, no
#: underflow to subnormals, whose relative error is larger
_NORMAL_RANGE = (1e-280, 1e280)


def _normal(x):
    """float(x) for a rational x, when it keeps a relative error of 2^-52 (x is 0, or its float
    lies in ``_NORMAL_RANGE``); None otherwise."""
    try:
        f = float(x)
    except OverflowError:
        return None
    size = abs(f)
    if _NORMAL_RANGE[0] < size < _NORMAL_RANGE[1]:
        return f
    return f if size == 0 and x == 0 else None


def _float_sign(a, c, b, e, d) -> int:
    """The sign of ``(a - c) + (b - e) sqrt(d)`` for rationals a, c, b, e and d > 0, when floats
    decide it for certain (``SIGN_MARGIN``); 0 when they do not (the terms cancel too closely, or
    a part lies beyond the range of floats), and the caller decides it in rationals.

    >>> from fractions import Fraction as F
    >>> _float_sign(F(3), 0, F(-2), 0, F(2)), _float_sign(F(1), F(2), F(1), 0, F(2))
    (1, 1)
    >>> _float_sign(F(577, 408), 0, F(-1), 0, F(2))      # 577/408 - sqrt(2) = 2.1e-6
    1
    >>> _float_sign(F(1607521, 1136689), 0, F(-1), 0, F(2))  # 2.7e-13 of its terms: rationals decide
    0
    >>> _float_sign(F(10) ** 400, 0, F(-1), 0, F(2))          # beyond floats: rationals decide
    0
    """
    fa, fc, fb, fe, fd = _normal(a), _normal(c), _normal(b), _normal(e), _normal(d)
    if fa is None or fc is None or fb is None or fe is None or fd is None:
        return 0
    root = math.sqrt(fd)
    total = (fa - fc) + (fb - fe) * root
    if abs(total) > SIGN_MARGIN * (abs(fa) + abs(fc) + (abs(fb) + abs(fe)) * root):
        return 1 if total > 0 else -1
    return 0


def _exact_sign(a, c, b, e, d) -> int:
    """The sign of ``(a - c) + (b - e) sqrt(d)`` (not 0: sqrt(d) is irrational and b != e), in
    integers: the differences over the products of their denominators, and their squares compared,
    without the reductions rational arithmetic would make.

    >>> from fractions import Fraction as F
    >>> _exact_sign(F(1607521, 1136689), 0, F(-1), 0, F(2)), _exact_sign(F(1), F(2), F(1, 3), 0, F(8))
    (-1, -1)
    """
    pn = a.numerator * c.denominator - c.numerator * a.denominator if c else a.numerator
    pd = a.denominator * c.denominator if c else a.denominator
    qn = b.numerator * e.denominator - e.numerator * b.denominator if e else b.numerator
    qd = b.denominator * e.denominator if e else b.denominator
    if pn >= 0 and qn >= 0:
        return 1 if pn or qn else 0
    if pn <= 0 and qn <= 0:
        return -1
    if pn * pn * qd * qd * d.denominator > qn * qn * d.numerator * pd * pd:
        return 1 if pn > 0 else -1
    return 1 if qn > 0 else -1


class QuadraticSurd:
    """The exact number ``a + b sqrt(d)`` (b != 0, d > 0 not a square of a rational).

    Arithmetic with rationals (int, Fraction, gmpy2.mpq) and with numbers of the same field is
    exact; with a float it gives a float. Build one through ``make``, which returns the plain
    rational when b = 0. Comparisons are exact; ``==`` with any rational or float is False (an
    irrational number equals none), and ``hash`` is consistent with ``==``.

    Parameters
    ----------
    a, b : rational
        The rational and surd parts (Fraction or ``gmpy2.mpq``), b != 0.
    d : rational
        The radicand, > 0 and not the square of a rational (not checked: ``root`` builds it).

    Raises
    ------
    UnsupportedRegimeError
        On arithmetic or comparison with a number of another field (another ``d``): an exact run
        holds one square root.

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> x = QuadraticSurd(F(1, 2), F(3), F(5))
    >>> str(x), round(float(x), 6), x > 7, -x < 0
    ('1/2+3*sqrt(5)', 7.208204, True, True)
    >>> x + QuadraticSurd(F(0), F(1), F(7))
    Traceback (most recent call last):
    ...
    thickflow_events.errors.UnsupportedRegimeError: exact arithmetic (docs/model.md §3.6) does not cover this state: ...
    """

    __slots__ = ("a", "b", "d")

    def __init__(self, a: Any, b: Any, d: Any) -> None:
        self.a, self.b, self.d = a, b, d

    @classmethod
    def root(cls, value: Any) -> QuadraticSurd:
        """``sqrt(value)`` for a rational ``value > 0`` that is not a square, written as ``b sqrt(d)``
        with d an integer freed of its square factors below 1000 (``sqrt(769/10000) = sqrt(769)/100``).

        Parameters
        ----------
        value : rational
            A Fraction or ``gmpy2.mpq``, > 0, not a square (``numbers.square_root`` gives the
            root of a square).

        Returns
        -------
        QuadraticSurd
            ``0 + b sqrt(d)``, its parts of the type of ``value``.

        Examples
        --------
        >>> from fractions import Fraction
        >>> QuadraticSurd.root(Fraction(8)) * QuadraticSurd.root(Fraction(8))
        Fraction(8, 1)
        >>> from fractions import Fraction
        >>> QuadraticSurd.root(Fraction(769, 10000))
        QuadraticSurd('0', '1/100', '769')
        """
        one = value / value
        n = int(value.numerator) * int(value.denominator)
        f = 1
        for p in _SMALL_PRIMES:
            while n % (p * p) == 0:
                n //= p * p
                f *= p
        return cls(0 * one, one * f / int(value.denominator), one * n)

    @classmethod
    def make(cls, a: Any, b: Any, d: Any) -> Any:
        """``a + b sqrt(d)``: the rational a itself when b is 0.

        Parameters
        ----------
        a, b, d : rational
            The parts, as for ``QuadraticSurd``.

        Returns
        -------
        QuadraticSurd or rational
            The number; ``a`` itself when ``b == 0``.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> QuadraticSurd.make(F(1), F(0), F(2)), QuadraticSurd.make(F(1), F(1), F(2))
        (Fraction(1, 1), QuadraticSurd('1', '1', '2'))
        """
        return a if b == 0 else cls(a, b, d)

    # --- coercion ------------------------------------------------------------------------------

    def _parts(self, other):
        """``(a, b)`` of other in this field, or None for a float (and NotImplemented otherwise)."""
        if isinstance(other, QuadraticSurd):
            if other.d != self.d:
                raise UnsupportedRegimeError(
                    law="exact arithmetic (docs/model.md §3.6)",
                    detail=f"this run needs two independent square roots, sqrt({self.d}) and sqrt({other.d}); "
                           f"an exact run holds one: run this scenario in float mode")
            return other.a, other.b
        if isinstance(other, float):
            return None
        if isinstance(other, int) or hasattr(other, "denominator"):
            return other, 0 * other
        return NotImplemented

    # --- arithmetic ----------------------------------------------------------------------------

    def __add__(self, other: Any) -> Any:
        """``self + other`` (and ``other + self``): exact with a rational or a number of this field.

        Parameters
        ----------
        other : int, rational, QuadraticSurd or float
            The other term.

        Returns
        -------
        QuadraticSurd, rational or float
            The sum: a rational when the surd parts cancel, a float with a float; NotImplemented
            for any other type.

        Raises
        ------
        UnsupportedRegimeError
            ``other`` lies in another field.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> x = QuadraticSurd.root(F(2))
        >>> x + 1, x + (-x), x + 0.5 == float(x) + 0.5
        (QuadraticSurd('1', '1', '2'), Fraction(0, 1), True)
        """
        p = self._parts(other)
        if p is NotImplemented:
            return p
        if p is None:
            return float(self) + other
        return QuadraticSurd.make(self.a + p[0], self.b + p[1], self.d)

    __radd__ = __add__

    def __sub__(self, other: Any) -> Any:
        """``self - other``: exact with a rational or a number of this field.

        Parameters
        ----------
        other : int, rational, QuadraticSurd or float
            The number to subtract.

        Returns
        -------
        QuadraticSurd, rational or float
            The difference: a rational when the surd parts cancel, a float with a float;
            NotImplemented for any other type.

        Raises
        ------
        UnsupportedRegimeError
            ``other`` lies in another field.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> x = QuadraticSurd.root(F(2))
        >>> x - 1, x - x, 3 - x
        (QuadraticSurd('-1', '1', '2'), Fraction(0, 1), QuadraticSurd('3', '-1', '2'))
        """
        p = self._parts(other)
        if p is NotImplemented:
            return p
        if p is None:
            return float(self) - other
        return QuadraticSurd.make(self.a - p[0], self.b - p[1], self.d)

    def __rsub__(self, other):
        p = self._parts(other)
        if p is NotImplemented:
            return p
        if p is None:
            return other - float(self)
        return QuadraticSurd.make(p[0] - self.a, p[1] - self.b, self.d)

    def __mul__(self, other: Any) -> Any:
        """``self * other`` (and ``other * self``): exact with a rational or a number of this field.

        Parameters
        ----------
        other : int, rational, QuadraticSurd or float
            The other factor.

        Returns
        -------
        QuadraticSurd, rational or float
            The product: a rational when its surd part vanishes, a float with a float;
            NotImplemented for any other type.

        Raises
        ------
        UnsupportedRegimeError
            ``other`` lies in another field.

        Examples
        --------
        >>> from fractions import Fraction as F
        >>> x = QuadraticSurd(F(1), F(1), F(2))
        >>> x * x, x * (x - 2), F(1, 2) * x
        (QuadraticSurd('3', '2', '2'), Fraction(1, 1), QuadraticSurd('1/2', '1/2', '2'))
        """
        p = self._parts(other)
        if p is NotImplemented:
            return p
        if p is None:
            return float(self) * other
        c, e = p
        return QuadraticSurd.make(self.a * c + self.b * e * self.d, self.a * e + self.b * c, self.d)

    __rmul__ = __mul__

    def _inverse(self):
        """``1 / self``, through the conjugate."""
        norm = self.a * self.a - self.b * self.b * self.d      # never 0: sqrt(d) is irrational
        return QuadraticSurd(self.a / norm, -self.b / norm, self.d)

    def __truediv__(self, other):
        p = self._parts(other)
        if p is NotImplemented:
            return p
        if p is None:
            return float(self) / other
        if isinstance(other, QuadraticSurd):
            return self * other._inverse()
        if other == 0:
            raise ZeroDivisionError("QuadraticSurd division by zero")
        return QuadraticSurd.make(self.a / other, self.b / other, self.d)

    def __rtruediv__(self, other):
        p = self._parts(other)
        if p is NotImplemented:
            return p
        if p is None:
            return other / float(self)
        return self._inverse() * other

    def __neg__(self):
        return QuadraticSurd(-self.a, -self.b, self.d)

    def __pos__(self):
        return self

    def __abs__(self):
        return -self if self._sign() < 0 else self

    # --- order ---------------------------------------------------------------------------------

    def _sign(self) -> int:
        """The exact sign of ``a + b sqrt(d)`` (never 0)."""
        a, b = self.a, self.b
        if a >= 0 and b > 0:
            return 1
        if a <= 0 and b < 0:
            return -1
        sign = _float_sign(a, 0, b, 0, self.d)
        if sign:
            return sign
        return _exact_sign(a, 0, b, 0, self.d)

    def _cmp(self, other):
        """The sign of self - other, or NotImplemented."""
        p = self._parts(other)
        if p is NotImplemented:
            return p
        if p is None:
            x = float(self)
            return (x > other) - (x < other)
        if p[1] == self.b:
            return (self.a > p[0]) - (self.a < p[0])
        sign = _float_sign(self.a, p[0], self.b, p[1], self.d)
        if sign:
            return sign
        return _exact_sign(self.a, p[0], self.b, p[1], self.d)

    def __lt__(self, other):
        c = self._cmp(other)
        return c if c is NotImplemented else c < 0

    def __le__(self, other):
        c = self._cmp(other)
        return c if c is NotImplemented else c <= 0

    def __gt__(self, other):
        c = self._cmp(other)
        return c if c is NotImplemented else c > 0

    def __ge__(self, other):
        c = self._cmp(other)
        return c if c is NotImplemented else c >= 0

    def __eq__(self, other):
        if isinstance(other, QuadraticSurd):
            return (self.a, self.b, self.d) == (other.a, other.b, other.d)
        if isinstance(other, float) or isinstance(other, int) or hasattr(other, "denominator"):
            return False                          # an irrational number equals no rational, and no float
        return NotImplemented

    def __ne__(self, other):
        eq = self.__eq__(other)
        return eq if eq is NotImplemented else not eq

    def __hash__(self):
        return hash((QuadraticSurd, self.a, self.b, self.d))

    def __bool__(self):
        return True

    # --- conversions ---------------------------------------------------------------------------

    def __float__(self):
        # b sqrt(d) as the root of b^2 d, whose float stays in range when d alone does not
        a, b = self.a, self.b
        root = math.copysign(math.sqrt(float(b * b * self.d)), float(b))
        if a == 0 or (a > 0) == (b > 0):
            return float(a) + root                      # the two terms add: no cancellation
        # they cancel: a + b sqrt(d) = (a^2 - b^2 d) / (a - b sqrt(d)), an exact numerator over a
        # denominator whose terms add, so the float keeps its relative precision
        num = a * a - b * b * self.d
        return float(Fraction(int(num.numerator), int(num.denominator)) / Fraction(float(a) - root))

    def __repr__(self):
        return f"QuadraticSurd('{self.a}', '{self.b}', '{self.d}')"

    def __str__(self):
        sign = "-" if self.b < 0 else "+"
        return f"{self.a}{sign}{abs(self.b)}*sqrt({self.d})"

    @classmethod
    def parse(cls, text: str, rational: Callable[[str], Any]) -> Any:
        """Read ``str(x)`` back (``"a+b*sqrt(d)"``), with a, b, d as ``rational``.

        Parameters
        ----------
        text : str
            The text, as ``str`` writes it.
        rational : type
            The rational type of the parts (``Fraction`` or ``gmpy2.mpq``), built from text.

        Returns
        -------
        QuadraticSurd or rational
            The number (``make``: the rational a when b is 0).

        Raises
        ------
        ValueError
            The text is not of the form ``a+b*sqrt(d)`` (or a part is not a rational).

        Examples
        --------
        >>> from fractions import Fraction
        >>> QuadraticSurd.parse("1/2-3*sqrt(5)", Fraction)
        QuadraticSurd('1/2', '-3', '5')
        >>> QuadraticSurd.parse("7", Fraction)
        Traceback (most recent call last):
        ...
        ValueError: not a number of the form a+b*sqrt(d): '7'
        """
        m = _TEXT.match(text)
        if m is None:
            raise ValueError(f"not a number of the form a+b*sqrt(d): {text!r}")
        a, sign, b, d = m.groups()
        b = rational(b)
        return cls.make(rational(a), -b if sign == "-" else b, rational(d))

    def __reduce__(self):
        return (QuadraticSurd, (self.a, self.b, self.d))

