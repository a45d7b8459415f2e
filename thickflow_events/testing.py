"""Hypothesis strategies for property tests of the thick-flow equations, and the invariant checks.

Needs Hypothesis (``pip install 'thickflow_events[hypothesis]'``, or the ``test`` extra).

Strategies:

- ``models(exact=True, backend=None, ratio=None)``: ``ThickFlow`` parameters as rationals with
  small denominators (floats with ``exact=False``);
- ``piles(model, ...)``: initial static piles ``[(x0, h0), ..., (0, hN)]``, every slope below
  theta_f;
- ``inflows(model, ...)``: schedules ``[(t0, q0), ...]`` with ramps, jumps, stops and restarts;
- ``far_boundaries(model, pile, ...)``: ``OpenEdge`` and ``ClosedWall`` at or left of the pile;
- ``scenarios(exact=True, ...)``: whole problems, as ``Scenario`` values.

``check_invariants(sim)`` (also ``thickflow_events.check_invariants``) asserts every invariant of
a run and raises ``InvariantError`` naming the one that fails.

Everything shrinks toward the simplest problem: v = v_u = theta_f = 1, a constant inflow of 1, an
empty flat floor and no far boundary; numbers toward small integers, schedules and piles toward
fewer pieces.

Importing Hypothesis registers ``models()`` for ``st.from_type(ThickFlow)`` (through the package's
``hypothesis`` entry point), so a test needs no import of this module for that.

>>> from hypothesis import given, reject, settings
>>> import thickflow_events as tfe
>>> @settings(max_examples=5, database=None)
... @given(scenarios())
... def test_invariants(scenario):
...     sim = scenario.simulation()
...     try:
...         for _ in sim.events():
...             tfe.check_invariants(sim)
...             if sim.event_count >= 10:
...                 break
...     except tfe.UnsupportedRegimeError:
...         reject()
>>> test_invariants()
>>> Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),), horizon=30)
Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),), horizon=30)
>>> Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),), horizon=30).kwargs
{'r0': 1}
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any, Iterable

try:
    from hypothesis import strategies as st
except ImportError as exc:                                   # pragma: no cover - depends on the install
    raise ImportError(
        "thickflow_events.testing needs Hypothesis: pip install 'thickflow_events[hypothesis]' "
        "(or the 'test' extra)") from exc

from . import engine as _engine  # noqa: F401 - the engine (and numpy) load with the kit, not in
#                                 a test's first example, whose time Hypothesis's deadline counts
from . import laws
from ._hypothesis import _hypothesis_setup_hook
from .checks import InvariantError, check_invariants
from .far import ClosedWall, OpenEdge
from .model import ThickFlow
from .numbers import Number

if TYPE_CHECKING:
    from .engine import Simulation

__all__ = ["models", "piles", "inflows", "far_boundaries", "scenarios", "Scenario",
           "check_invariants", "InvariantError"]

F = Fraction


# --- numbers -------------------------------------------------------------------------------------

@functools.lru_cache(maxsize=None)
def _rationals(lo, hi, *, pivot=0, den=8):
    """Rationals in [lo, hi] with denominator at most ``den``, shrinking to ``pivot`` (an integer
    in [lo, hi]), then toward small denominators. One strategy per set of arguments: strategies
    drawn inside others are built once, not at every draw."""
    lo, hi = F(lo), F(hi)

    @st.composite
    def draw_one(draw):
        d = draw(st.integers(1, den))
        a, b = math.ceil(lo * d), math.floor(hi * d)
        if b < a:
            return F(pivot)
        centre = min(max(pivot * d, a), b)
        return F(centre + draw(st.integers(a - centre, b - centre)), d)

    return draw_one()


def _number(x):
    """An int when x is a whole Fraction, else x (for readable values and reprs)."""
    return int(x) if isinstance(x, Fraction) and x.denominator == 1 else x


def _ratio_param(ratio):
    """The strategy of v / v_u: the default range, the strategy given, or the one value given."""
    if ratio is None:
        return _rationals(F(1, 20), 5, pivot=1, den=10)
    if isinstance(ratio, st.SearchStrategy):
        return ratio
    return st.just(F(ratio))


# --- models --------------------------------------------------------------------------------------

def _model_params(ratio: Any = None) -> st.SearchStrategy[tuple[Any, Any, Any]]:
    """(v, v_u, theta_f) as rationals: v_u in [1/4, 4], v / v_u in [1/20, 5] (or ``ratio``),
    theta_f in [1/10, 3]; each shrinks to 1."""
    return st.tuples(_rationals(F(1, 4), 4, pivot=1, den=4), _ratio_param(ratio),
                     _rationals(F(1, 10), 3, pivot=1, den=10)).map(
        lambda p: (_number(p[1] * p[0]), _number(p[0]), _number(p[2])))


def models(exact: bool = True, backend: str | None = None,
           ratio: Number | st.SearchStrategy[Any] | None = None) -> st.SearchStrategy[ThickFlow]:
    """``ThickFlow`` models with rational parameters of small denominators.

    v_u lies in [1/4, 4] and theta_f in [1/10, 3]; each shrinks to 1.

    Parameters
    ----------
    exact : bool, optional
        True (the default) for exact models; False for float models (the same rationals, as
        floats).
    backend : {"fractions", "gmpy2"} or None, optional
        Passed to ``ThickFlow`` (``"gmpy2"`` needs the ``fast`` extra).
    ratio : number or strategy, optional
        Fixes v / v_u, or draws it from a strategy; by default it lies in [1/20, 5].

    Returns
    -------
    hypothesis.strategies.SearchStrategy
        A strategy of ``ThickFlow``.

    Examples
    --------
    >>> from hypothesis import given, settings
    >>> @settings(max_examples=10, database=None)
    ... @given(models(ratio=Fraction(3, 10)))
    ... def test_ratio(m):
    ...     assert m.exact and m.v / m.v_u == Fraction(3, 10) and 0 < m.theta_f <= 3
    >>> test_ratio()
    """
    kw: dict[str, Any] = {} if backend is None else {"backend": backend}
    return _model_params(ratio).map(lambda p: ThickFlow(*p, exact=exact, **kw))


def _exact_params(model):
    """The model's parameters as rationals."""
    return tuple(F(x) for x in (model.v, model.v_u, model.theta_f))


# --- piles ---------------------------------------------------------------------------------------

def _slope_fraction(edge_cases):
    """A static slope in units of theta_f: flat first, up to 9/10 (or, with edge cases, exactly
    critical and within 1e-6 of it), and counter-slopes down to -1."""
    plain = _rationals(-1, F(9, 10), pivot=0, den=10)
    if not edge_cases:
        return plain
    near = st.sampled_from([F(1, 10), F(1, 1000), F(1, 10**6)]).map(lambda eps: 1 - eps)
    return st.one_of(plain, st.just(F(1)), near)


@st.composite
def _pile(draw, piece, max_pieces, lam, theta):
    """The draw of ``piles``: pieces laid from the wall leftwards, shifted to a drawn base."""
    pieces = draw(st.lists(piece, max_size=max_pieces))
    base = draw(_rationals(0, 2, pivot=0, den=4)) * lam * theta
    x, h = F(0), F(0)
    pts = [(x, h)]
    for width, a in pieces:
        x = x - width * lam
        h = h - a * theta * width * lam
        pts.append((x, h))
    pts.reverse()
    low = min(p[1] for p in pts)
    return [(_number(px), _number(ph - low + base)) for px, ph in pts]


def piles(model: ThickFlow, *, max_pieces: int = 4, edge_cases: bool = False,
          scale: Number = 1) -> st.SearchStrategy[list[tuple[Any, Any]]]:
    """Initial static piles ``[(x0, h0), ..., (0, hN)]`` for ``model``.

    A pile is up to ``max_pieces`` straight pieces, laid from the wall leftwards; each is between
    1/10 and 3 layer widths long (the layer width of an inflow ``scale``) and its slope lies between
    -theta_f (a counter-slope) and 9/10 theta_f. With ``edge_cases=True`` slopes may also be
    exactly critical or within 1e-6 of it, and pieces as short as 1/1000 of a layer width. The
    heights are shifted so that the lowest point is a drawn height >= 0. Shrinks to the empty flat
    floor ``[(0, 0)]``, then to fewer and flatter pieces.

    Parameters
    ----------
    model : ThickFlow
        The model whose theta_f and layer width scale the pile.
    max_pieces : int, optional
        At most this many straight pieces (default 4).
    edge_cases : bool, optional
        Also draw critical and near-critical slopes and tiny pieces.
    scale : number, optional
        The inflow whose layer width sets the pieces' lengths (default 1).

    Returns
    -------
    hypothesis.strategies.SearchStrategy
        A strategy of lists of ``(x, h)`` pairs (ints where whole, else Fractions), ending at x = 0.

    Examples
    --------
    >>> from hypothesis import given, settings
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> @settings(max_examples=10, database=None)
    ... @given(piles(m, max_pieces=2))
    ... def test_piles(pile):
    ...     assert pile[-1][0] == 0 and len(pile) <= 3 and min(h for _, h in pile) >= 0
    ...     slopes = [(b[1] - a[1]) / (b[0] - a[0]) for a, b in zip(pile, pile[1:])]
    ...     assert all(s < m.theta_f for s in slopes)
    >>> test_piles()
    """
    exact = _exact_model(model)
    lam = F(laws.layer_width(exact, F(scale)))
    theta = laws.slope_deficit(exact, 0)                # theta_f: the deficit of a flat slope
    widths = _rationals(F(1, 10), 3, pivot=1, den=10)
    if edge_cases:
        widths = st.one_of(widths, st.sampled_from([F(1, 100), F(1, 1000)]))
    piece = st.tuples(widths, _slope_fraction(edge_cases))

    return _pile(piece, max_pieces, lam, theta)


def _exact_model(model):
    """An exact model with the parameters of ``model`` (for the rational scales of a draw)."""
    if model.exact and model.backend == "fractions":
        return model
    return ThickFlow(*_exact_params(model))


# --- inflows -------------------------------------------------------------------------------------

@st.composite
def _inflow(draw, tau, gaps, level, moves, max_pieces):
    """The draw of ``inflows``: a start, then up to ``max_pieces`` moves after drawn gaps."""
    pts = [(F(0), draw(level))]
    t = F(0)
    for _ in range(draw(st.integers(0, max_pieces))):
        t = t + draw(gaps) * tau
        q = pts[-1][1]
        if q == 0:                                   # dry: restart with a jump, or stay dry
            if draw(st.booleans()):
                pts.append((t, F(0)))
            else:
                pts += [(t, F(0)), (t, draw(level))]
            continue
        move = draw(st.sampled_from(moves))
        if move == "hold":
            pts.append((t, q))
        elif move == "ramp":
            pts.append((t, draw(level)))
        elif move == "jump":
            new = draw(level)
            pts += [(t, q)] + ([(t, new)] if new != q else [])
        elif move == "stop":
            pts += [(t, q), (t, F(0))]
        else:
            pts.append((t, F(0)))
    return [(_number(a), _number(b)) for a, b in pts]



def inflows(model: ThickFlow, *, max_pieces: int = 4, edge_cases: bool = False,
            stops: bool = True) -> st.SearchStrategy[list[tuple[Any, Any]]]:
    """Inflow schedules ``[(0, q0), (t1, q1), ...]`` for ``model``.

    Up to ``max_pieces`` moves after the start, each after a gap of 1/10 to 3 times the first
    event time of r0 = 1: hold, ramp to a new level, jump to a new level, and (with ``stops``)
    stop with a jump or a ramp down to 0; after a stop the pouring may restart with a jump. Levels
    lie in [1/4, 3]. Pouring never ramps up from 0 (the laws do not cover that; see
    ``scenarios``). With ``edge_cases=True`` the gaps may be as short as 1/1000 of that time, so
    stops, restarts and jumps come close together. Shrinks to ``[(0, 1)]``, a constant inflow.

    Parameters
    ----------
    model : ThickFlow
        The model whose first event time scales the gaps.
    max_pieces : int, optional
        At most this many moves after the start (default 4).
    edge_cases : bool, optional
        Also draw very short gaps.
    stops : bool, optional
        Allow the pouring to stop (default True).

    Returns
    -------
    hypothesis.strategies.SearchStrategy
        A strategy of lists of ``(t, q)`` pairs starting at ``(0, q0)`` with q0 > 0.

    Examples
    --------
    >>> from hypothesis import given, settings
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))
    >>> @settings(max_examples=10, database=None)
    ... @given(inflows(m, stops=False))
    ... def test_inflows(flow):
    ...     assert flow[0][0] == 0 and all(Fraction(1, 4) <= q <= 3 for _, q in flow)
    ...     assert all(a[0] <= b[0] for a, b in zip(flow, flow[1:]))
    >>> test_inflows()
    """
    tau = F(laws.first_event_time(_exact_model(model), 1))
    gaps = _rationals(F(1, 10), 3, pivot=1, den=10)
    if edge_cases:
        gaps = st.one_of(gaps, st.sampled_from([F(1, 100), F(1, 1000)]))
    level = _rationals(F(1, 4), 3, pivot=1, den=4)
    moves = ["hold", "ramp", "jump"] + (["stop", "rampstop"] if stops else [])

    return _inflow(tau, gaps, level, tuple(moves), max_pieces)


# --- far boundaries ------------------------------------------------------------------------------

def far_boundaries(model: ThickFlow, pile: list[tuple[Any, Any]] | None = None, *,
                   kinds: Iterable[str] = ("edge", "closed"),
                   edge_cases: bool = False) -> st.SearchStrategy[OpenEdge | ClosedWall]:
    """``OpenEdge(at=...)`` or ``ClosedWall(at=...)`` at or left of the foot of ``pile``.

    The distance from the foot (or from the wall, with no pile) is 1/2 to 6 layer widths of r0 = 1;
    with ``edge_cases=True`` also exactly at the foot (when the pile has one) or a hair (1/1000 of a
    layer width) left of it.

    Parameters
    ----------
    model : ThickFlow
        The model whose layer width scales the distance.
    pile : list of (x, h), optional
        The pile, whose first point is its foot; None for the empty floor.
    kinds : iterable of {"edge", "closed"}, optional
        Which boundaries to draw (default both).
    edge_cases : bool, optional
        Also draw a boundary exactly at the foot, or a hair left of it.

    Returns
    -------
    hypothesis.strategies.SearchStrategy
        A strategy of ``OpenEdge`` and ``ClosedWall``.

    Examples
    --------
    >>> from hypothesis import given, settings
    >>> m = ThickFlow(Fraction(3, 10), 1, Fraction(1, 2))       # layer width 13/5
    >>> @settings(max_examples=10, database=None)
    ... @given(far_boundaries(m, [(-4, 0), (0, 1)], kinds=["closed"]))
    ... def test_far(far):
    ...     assert isinstance(far, ClosedWall) and -4 - 6 * Fraction(13, 5) <= far.at <= -4 - Fraction(13, 10)
    >>> test_far()
    """
    lam = F(laws.layer_width(_exact_model(model), 1))
    foot = F(pile[0][0]) if pile else F(0)
    gaps = _rationals(F(1, 2), 6, pivot=2, den=4)
    if edge_cases:
        gaps = st.one_of(gaps, st.sampled_from([F(1, 1000)] + ([F(0)] if foot < 0 else [])))
    kinds = list(kinds)
    makers = {"edge": OpenEdge, "closed": ClosedWall}
    return st.tuples(st.sampled_from(kinds), gaps).map(
        lambda p: makers[p[0]](at=_number(foot - p[1] * lam)))


# --- scenarios -----------------------------------------------------------------------------------

def _show(x):
    """A value written so that ``eval`` with Fraction, OpenEdge and ClosedWall in scope rebuilds it."""
    if isinstance(x, Fraction):
        return repr(x) if x.denominator != 1 else str(x.numerator)
    if isinstance(x, (list, tuple)):
        inner = ", ".join(_show(y) for y in x)
        return f"({inner},)" if isinstance(x, tuple) and len(x) == 1 else (
            f"({inner})" if isinstance(x, tuple) else f"[{inner}]")
    if isinstance(x, (OpenEdge, ClosedWall)):
        return f"{type(x).__name__}(at={_show(x.at)})"
    return repr(x)


@dataclass(frozen=True, repr=False)
class Scenario:
    """One problem: the model's parameters, the inflow, the pile, the far boundary, and a horizon.

    ``kwargs`` are the keyword arguments of ``Simulation`` (``r0`` or ``inflow``, and ``pile`` and
    ``far`` when given); ``model`` builds the ``ThickFlow`` (exact, or float with ``exact=False``);
    ``simulation(**options)`` a fresh ``Simulation`` (options such as ``check=True`` or
    ``history=True`` pass through). ``horizon`` is a time by which the problem's events have
    happened: the last change of the inflow plus twice the time grains take to roll across the
    problem's extent (a layer width, the pile, the far boundary). The repr is a
    call that rebuilds the scenario, given ``Fraction``, ``OpenEdge`` and ``ClosedWall``.
    Every number is an exact rational; ``exact=False`` turns them into floats on the way in.

    Parameters
    ----------
    v, v_u, theta_f : int or Fraction
        The model's parameters.
    inflow : tuple of (t, q)
        The inflow schedule; a single point ``((0, r0),)`` is a constant inflow.
    pile : tuple of (x, h), optional
        The initial pile, or None for the empty floor.
    far : OpenEdge, ClosedWall or None, optional
        The far boundary.
    horizon : number, optional
        A time by which the problem's events have happened (``scenarios`` sets it).
    exact : bool, optional
        False for a float model (default True).
    backend : str, optional
        The exact backend, passed to ``ThickFlow``.

    Examples
    --------
    >>> s = Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),),
    ...              far=ClosedWall(at=-3), horizon=30)
    >>> s
    Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),), far=ClosedWall(at=-3), horizon=30)
    >>> eval(repr(s)) == s, s.simulation().cell_period
    (True, Fraction(13, 1))
    """

    v: Any
    v_u: Any
    theta_f: Any
    inflow: tuple
    pile: tuple | None = None
    far: Any = None
    horizon: Any = None
    exact: bool = True
    backend: str | None = None

    @property
    def model(self) -> ThickFlow:
        """The ``ThickFlow`` of this scenario (a new one at each call).

        Examples
        --------
        >>> s = Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),))
        >>> s.model.k, s.floated().model.exact
        (Fraction(10, 13), False)
        """
        if self.backend is None:
            return ThickFlow(self.v, self.v_u, self.theta_f, exact=self.exact)
        return ThickFlow(self.v, self.v_u, self.theta_f, exact=self.exact, backend=self.backend)

    @property
    def kwargs(self) -> dict[str, Any]:
        """The keyword arguments of ``Simulation(model, **kwargs)``.

        ``r0`` for a one-point inflow, ``inflow`` otherwise; ``pile`` and ``far`` when given.

        Examples
        --------
        >>> Scenario(v=1, v_u=1, theta_f=1, inflow=((0, 1), (2, 0)), pile=((-1, 0), (0, 0))).kwargs
        {'inflow': [(0, 1), (2, 0)], 'pile': [(-1, 0), (0, 0)]}
        """
        kw = {}
        if len(self.inflow) == 1:
            kw["r0"] = self.inflow[0][1]
        else:
            kw["inflow"] = [tuple(p) for p in self.inflow]
        if self.pile is not None:
            kw["pile"] = [tuple(p) for p in self.pile]
        if self.far is not None:
            kw["far"] = self.far
        return kw

    def simulation(self, **options: Any) -> Simulation:
        """A fresh ``Simulation`` of this scenario.

        Parameters
        ----------
        **options : bool
            ``check``, ``history`` and ``fast``, passed to ``Simulation``.

        Returns
        -------
        Simulation
            A new run at t = 0.

        Examples
        --------
        >>> s = Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),), horizon=30)
        >>> sim = s.simulation(history=True)
        >>> len(sim.run_until(s.horizon)), len(sim.history)
        (3, 3)
        """
        from .engine import Simulation
        return Simulation(self.model, **self.kwargs, **options)

    def floated(self) -> Scenario:
        """The same scenario in float mode.

        Returns
        -------
        Scenario
            A copy with ``exact=False``.

        Examples
        --------
        >>> s = Scenario(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2), inflow=((0, 1),)).floated()
        >>> s.exact, round(s.simulation().run_events(1)[0].time, 9)
        (False, 8.666666667)
        """
        return _replace(self, exact=False)

    def __repr__(self):
        parts = [f"v={_show(F(self.v))}", f"v_u={_show(F(self.v_u))}", f"theta_f={_show(F(self.theta_f))}",
                 f"inflow={_show(tuple(tuple(F(a) for a in p) for p in self.inflow))}"]
        if self.pile is not None:
            parts.append(f"pile={_show(tuple(tuple(F(a) for a in p) for p in self.pile))}")
        if self.far is not None:
            parts.append(f"far={_show(type(self.far)(at=F(self.far.at)))}")
        if self.horizon is not None:
            parts.append(f"horizon={_show(F(self.horizon))}")
        if not self.exact:
            parts.append("exact=False")
        if self.backend is not None:
            parts.append(f"backend={self.backend!r}")
        return f"Scenario({', '.join(parts)})"


def _replace(s: Scenario, **changes: Any) -> Scenario:
    """A copy of the scenario with some fields changed."""
    from dataclasses import replace
    return replace(s, **changes)


def _horizon(model, inflow, pile, far):
    """The last change of the inflow plus twice the time grains take to roll across the problem's extent."""
    em = _exact_model(model)
    lam = F(laws.layer_width(em, 1))
    extent = max([lam] + ([-F(pile[0][0])] if pile else []) + ([-F(far.at)] if far is not None else []))
    crossing = F(laws.first_event_time(em, 1)) * extent / lam           # extent / v
    t_last = F(inflow[-1][0])
    return _number(t_last + 2 * crossing)


def scenarios(exact: bool = True, *, backend: str | None = None,
              ratio: Number | st.SearchStrategy[Any] | None = None, max_pieces: int = 3,
              max_pile_pieces: int = 3, pile: bool = True, far: bool = True,
              edge_cases: bool = False) -> st.SearchStrategy[Scenario]:
    """Whole problems as ``Scenario`` values.

    What a drawn scenario is, by default: a model from ``models(ratio=ratio)``, an inflow from
    ``inflows`` (at most ``max_pieces`` moves; jumps, ramps, stops and restarts by a jump), maybe
    a pile from ``piles`` (at most ``max_pile_pieces`` pieces, slopes in [-theta_f, 9/10 theta_f],
    no cliff), and maybe (``far=True``) an open edge or a closed wall from ``far_boundaries``.

    What it guarantees: every scenario is a valid input (``Simulation`` accepts it), and avoids the
    situations the laws are known to refuse from the start: pouring that ramps up continuously from
    0, cliffs in the pile, near-critical slopes. It does not guarantee that a run stays inside the
    laws: a drawn problem can still reach, later in the run, a state for which no law is written,
    and the run then raises ``UnsupportedRegimeError`` with the time, the place and the law. With
    the defaults that is about 4% of the draws (measured over 1000): a regime-B tail left by a ramp
    down to 0 with r_x = 0 just below it (docs/model.md §3.3, about 2%); a jump reaching a closed wall
    while R_x < k theta_f, or a step of h that a closed wall reflects reaching a tail (docs/model.md §3.5,
    about 2%, so ``far=False`` avoids half of them). Tests about something else should catch it
    and ``hypothesis.reject()`` the draw.

    ``edge_cases=True`` adds near-critical and critical slopes, tiny pieces, stops and restarts
    close together, and far boundaries at the pile's foot or a hair from it: those are the draws
    most likely to find a bug, and to raise ``UnsupportedRegimeError``.

    Parameters
    ----------
    exact : bool, optional
        False for float scenarios (the same rationals, turned into floats).
    backend : str, optional
        The exact backend of the scenarios' models.
    ratio : number or strategy, optional
        v / v_u, as for ``models``.
    max_pieces, max_pile_pieces : int, optional
        Bounds on the inflow's moves and the pile's pieces (default 3 each).
    pile, far : bool, optional
        Whether to draw piles and far boundaries at all (default True).
    edge_cases : bool, optional
        Draw the edge cases too.

    Returns
    -------
    hypothesis.strategies.SearchStrategy
        A strategy of ``Scenario``.

    Examples
    --------
    >>> from hypothesis import given, settings
    >>> @settings(max_examples=10, database=None)
    ... @given(scenarios(pile=False, far=False))
    ... def test_plain(s):
    ...     assert s.pile is None and s.far is None and s.horizon > s.inflow[-1][0]
    ...     assert s.simulation().inflow_mass(0) == 0
    >>> test_plain()
    """

    @st.composite
    def draw_scenario(draw):
        params = draw(_model_params(ratio))
        model = ThickFlow(*params)
        flow = draw(inflows(model, max_pieces=max_pieces, edge_cases=edge_cases))
        heap = draw(st.none() | piles(model, max_pieces=max_pile_pieces, edge_cases=edge_cases)) if pile else None
        if heap is not None and len(heap) == 1 and heap[0][1] == 0:
            heap = None                                   # the empty flat floor is no pile
        end = draw(st.none() | far_boundaries(model, heap, edge_cases=edge_cases)) if far else None
        return Scenario(*params, inflow=tuple(flow), pile=None if heap is None else tuple(heap), far=end,
                        horizon=_horizon(model, flow, heap, end), exact=exact, backend=backend)

    return draw_scenario()


# --- the type strategy ---------------------------------------------------------------------------

_hypothesis_setup_hook()           # st.from_type(ThickFlow), also where the entry point is not installed
