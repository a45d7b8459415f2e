"""Robustness: random piles and schedules, valid or not, end in one of three ways, never another.

Each scenario must either run with ``_check()`` passing after every event, or raise
``UnsupportedRegimeError``, or (for bad input only) raise ValueError/TypeError. Any other exception
is a bug. Seed and count: ``pytest tests/test_stress.py --stress-seed S --stress-count N``.
"""

import random
from collections import Counter
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

import thickflow_events as tfe

from scenarios import random_inflow, random_model_args, random_pile, rational

EVENTS = 60


def spoil(rng, pile, inflow, theta_f):
    """Make the input invalid in one random way; returns (pile, inflow, what)."""
    what = rng.choice(["steep", "order", "negative", "late", "wall", "triple"])
    pile = list(pile or [(Fraction(-2), Fraction(0)), (Fraction(0), Fraction(0))])
    inflow = list(inflow)
    if what == "steep" and len(pile) >= 2:
        (xa, ha), (xb, _) = pile[-2], pile[-1]
        pile[-1] = (xb, ha + 2 * theta_f * (xb - xa))
    elif what == "order" and len(pile) >= 2:
        pile[0], pile[1] = pile[1], pile[0]
    elif what == "negative":
        inflow.append((inflow[-1][0] + 1, Fraction(-1, 3)))
    elif what == "late":
        inflow[0] = (Fraction(1), inflow[0][1])
    elif what == "triple":
        t, q = inflow[-1]
        inflow += [(t + 1, q), (t + 1, q), (t + 1, q)]
    else:
        pile[-1] = (Fraction(-1, 2), pile[-1][1])
    return pile, inflow, what


def outcome(seed):
    """Run the scenario of this seed; return 'ok', 'unsupported' or 'invalid'; raise on a bug."""
    return classify(seed)[0]


def classify(seed):
    """``(outcome, valid)`` for the scenario of this seed: whether it was meant to be valid, and
    what the engine made of it ('ok', 'unsupported', 'invalid'); any other exception is raised."""
    rng = random.Random(seed)
    v, v_u, theta_f = random_model_args(rng)
    model = tfe.ThickFlow(v, v_u, theta_f)
    pile = random_pile(rng, theta_f) if rng.random() < 0.7 else None
    inflow = random_inflow(rng)
    far = None
    if rng.random() < 0.3:
        start = -pile[0][0] if pile else 0
        at = -(start + rational(rng, 1, 10))
        far = tfe.ClosedWall(at=at) if rng.random() < 0.5 else tfe.OpenEdge(at=at)
    valid = rng.random() < 0.85
    if not valid:
        pile, inflow, _ = spoil(rng, pile, inflow, theta_f)
    try:
        sim = tfe.Simulation(model, inflow=inflow, pile=pile, far=far, check=True)
    except (ValueError, TypeError):
        if valid:
            raise
        return "invalid", valid
    except tfe.UnsupportedRegimeError:
        return "unsupported", valid
    assert valid, f"seed {seed}: invalid input accepted: pile={pile} inflow={inflow}"
    try:
        sim.run_events(EVENTS)
    except tfe.UnsupportedRegimeError as exc:
        assert exc.time is not None and exc.x is not None and "docs/model.md" in exc.law
        return "unsupported", valid
    return "ok", valid


@pytest.mark.slow
def test_seeded_stress(request):
    """Hundreds of random scenarios (``--stress-count``, 600 by default): every one runs checked, or
    says unsupported, or rejects bad input."""
    seed0 = request.config.getoption("--stress-seed")
    count = request.config.getoption("--stress-count")
    tally = Counter()
    for seed in range(seed0, seed0 + count):
        try:
            tally[outcome(seed)] += 1
        except Exception as exc:                      # report the seed that broke it
            raise AssertionError(f"seed {seed}: {type(exc).__name__}: {exc}") from exc
    assert tally["ok"] >= 0.7 * count, tally          # the laws cover most random scenarios
    assert tally["invalid"] > 0


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(st.integers(min_value=0, max_value=2**63))
def test_hypothesis_stress(seed):
    """Hypothesis-drawn seeds: invalid input, and only that, is refused as invalid; valid input runs
    checked after every event or stops where a law is missing."""
    result, valid = classify(seed)
    assert (result == "invalid") == (not valid), (seed, result, valid)


@pytest.mark.parametrize("seed,expected", [(10757, "ok")])
def test_seeds_that_once_broke_the_engine(seed, expected):
    """Seeds that found bugs stay in the suite, with the outcome they have now (10757: a zero-width
    break merged at a closed wall; it runs its 60 events checked)."""
    assert classify(seed) == (expected, True)
