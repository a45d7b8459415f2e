"""Fuzz: wide random valid scenarios (``fuzzgen.py``) run exact and as floats, one property per test.

A fixed slice of seeds runs every time; a small random slice is drawn on top, from
``THICKFLOW_FUZZ_SEED`` if set (its seeds are printed in any failure message, and
``python benchmarks/fuzz.py --seeds N`` replays one). The wall-clock budget per run is only a
guard against a run that never returns; every assertion is on outcomes, not on times.

    pytest tests/test_fuzz.py
    THICKFLOW_FUZZ_SEED=12345 pytest tests/test_fuzz.py
"""

import math
import os
import random
import time
import types
from fractions import Fraction

import pytest

import thickflow_events as tfe

import fuzzgen

FIXED = range(20261215, 20261215 + 120)
RANDOM_COUNT = 12
EVENT_CAP = 250
BUDGET = 60.0
SHOWN = 5

_RANDOM_BASE = int(os.environ.get("THICKFLOW_FUZZ_SEED", random.SystemRandom().randrange(10**9)))
RANDOM = range(_RANDOM_BASE, _RANDOM_BASE + RANDOM_COUNT)
_cache = {}


def results(which):
    """Outcomes of every seed of the slice ('fixed' or 'random'), each run once per session."""
    if which not in _cache:
        seeds = FIXED if which == "fixed" else RANDOM
        _cache[which] = [fuzzgen.run_pair(tfe, s, event_cap=EVENT_CAP, budget=BUDGET) for s in seeds]
    return _cache[which]


def failures(which, bad, message):
    """An assertion message: how many, the first seeds with their messages, how to replay."""
    lines = [f"{len(bad)} of {len(results(which))} scenarios ({which} slice"
             + (f", THICKFLOW_FUZZ_SEED={_RANDOM_BASE}" if which == "random" else "")
             + f"; package {os.path.dirname(tfe.__file__)})"]
    for r in bad[:SHOWN]:
        lines.append(f"seed {r['seed']} [{r['label']}]: {message(r)}")
    lines.append("replay: python benchmarks/fuzz.py --seeds "
                 + ",".join(str(r["seed"]) for r in bad[:SHOWN]))
    return "\n".join(lines)


SLICES = ["fixed", "random"]


# --- the generator ---------------------------------------------------------------------------------

def test_generator_gives_valid_inputs_only():
    """Every generated scenario is valid: slopes <= theta_f, drops only toward the wall, times non-decreasing."""
    for seed in range(400):
        s = fuzzgen.scenario(seed)
        v, v_u, theta_f = s["model"]
        assert min(v, v_u, theta_f) > 0 and Fraction(1, 1000) <= v / v_u <= 1000
        assert Fraction(1, 1000) <= theta_f <= 100
        kw = s["kwargs"]
        assert ("r0" in kw) != ("inflow" in kw)
        for x in list(s["model"]) + [s["horizon"]]:
            assert isinstance(x, Fraction)
        pile = kw.get("pile")
        if pile:
            assert pile[-1][0] == 0
            assert len(pile) == 1 or pile[-2][0] < 0, (seed, "no drop at the wall")
            for (xa, ha), (xb, hb) in zip(pile, pile[1:]):
                assert xa <= xb, (seed, xa, xb)
                if xa == xb:
                    assert ha > hb, (seed, "a cliff must drop toward the wall")
                else:
                    assert (hb - ha) / (xb - xa) <= theta_f, (seed, xa, xb)
            assert all(not (a[0] == b[0] == c[0]) for a, b, c in zip(pile, pile[1:], pile[2:]))
        if "inflow" in kw:
            pts = kw["inflow"]
            assert pts[0][0] == 0
            assert len(pts) == 1 or pts[1][0] > 0, (seed, "no jump at t = 0")
            times = [t for t, _ in pts]
            assert times == sorted(times) and all(q >= 0 for _, q in pts)
            assert max(times.count(t) for t in times) <= 2
            assert s["horizon"] > times[-1]
        else:
            assert kw["r0"] > 0
        if "far" in kw:
            assert kw["far"].at < 0 and kw["far"].at <= (pile[0][0] if pile else 0)


def test_generator_is_a_pure_function_of_the_seed():
    """The same seed gives the same scenario, and floated() only converts the numbers."""
    a, b = fuzzgen.scenario(77), fuzzgen.scenario(77)
    assert a["label"] == b["label"] and a["horizon"] == b["horizon"] and a["model"] == b["model"]
    assert a["kwargs"].keys() == b["kwargs"].keys()
    f = fuzzgen.floated(a)
    assert f["model"] == tuple(float(x) for x in a["model"])
    assert f["horizon"] == float(a["horizon"])
    assert all(isinstance(x, float) for x in f["model"])


def test_generator_covers_the_families():
    """The draws include terraces, critical piles, cliffs, zigzags, long schedules, ramps from 0 and both far boundaries."""
    labels = " ".join(fuzzgen.scenario(s)["label"] for s in range(600))
    for part in ("terrace(100)", "critical", "near-critical", "cliff(", "zigzag(", "long(",
                 "ramp from 0", "edge@", "closed@", "@wall", "@foot"):
        assert part in labels, part


# --- the measuring tools -------------------------------------------------------------------------

def test_l1_distance_is_exact():
    """The L1 distance of two piecewise-linear profiles is exact, sign changes and jumps included."""
    f = tfe.PiecewiseLinear([(Fraction(-2), 0), (Fraction(0), 2)])
    g = tfe.PiecewiseLinear([(Fraction(-2), 2), (Fraction(0), 0)])
    assert fuzzgen.l1_distance(f, g, -2) == 2                  # two triangles of area 1
    jump = tfe.PiecewiseLinear([(Fraction(-1), 1, 0)])         # 1 left of -1, 0 right of it
    zero = tfe.PiecewiseLinear([], constant=Fraction(0))
    assert fuzzgen.l1_distance(jump, zero, -3) == 2
    shifted = tfe.PiecewiseLinear([(-1.0 - 2.0 ** -20, 1.0, 0.0)])
    assert fuzzgen.l1_distance(shifted, jump, -3) == Fraction(1, 2 ** 20)


def _fake_engine(*, stall=False, leak=False, crash=False, slow=False):
    """A stand-in module with the public names, misbehaving in one chosen way."""
    class Unsupported(Exception):
        pass

    class Ev:
        def __init__(self, t):
            self.time, self.x, self.kind = t, 0, types.SimpleNamespace(value="fake")

    class Sim:
        def __init__(self, model, **kw):
            self.time, self.n, self.zero = model.zero, 0, model.zero

        def next_event_time(self):
            return self.zero if stall else self.time + 1

        def step(self):
            self.n += 1
            if slow:
                time.sleep(0.05)
            if crash and self.n == 3:
                raise KeyError("lost break")
            if not stall:
                self.time += 1
            return Ev(self.time)

        def run_until(self, t):
            self.time = t

        def mass(self):
            return self.time * (2 if leak else 1)

        def inflow_mass(self):
            return self.time

        def outflow(self):
            return self.zero

        def profiles(self):
            c = tfe.PiecewiseLinear([], constant=self.zero)
            return c, c

    class Model:
        def __init__(self, *a):
            self.zero = type(a[0])(0)

    return types.SimpleNamespace(ThickFlow=Model, Simulation=Sim, UnsupportedRegimeError=Unsupported,
                                 OpenEdge=tfe.OpenEdge, ClosedWall=tfe.ClosedWall)


def test_runner_reports_what_a_wrong_engine_does():
    """The runner calls a stall a hang, a run that outlasts its budget while it still progresses
    slow, a stray exception internal, and a mass leak a broken balance."""
    s = {"model": (Fraction(1), Fraction(1), Fraction(1)), "kwargs": {"r0": Fraction(1)},
         "horizon": Fraction(50), "label": "fake"}
    assert fuzzgen.run_mode(_fake_engine(), s)["status"] == "ok"
    assert fuzzgen.run_mode(_fake_engine(stall=True), s)["status"] == "hang"
    out = fuzzgen.run_mode(_fake_engine(slow=True), s, budget=0.5)
    assert out["status"] == "slow" and 0 < out["events"] < 50
    out = fuzzgen.run_mode(_fake_engine(crash=True), s)
    assert out["status"] == "internal" and "KeyError" in out["message"]
    assert fuzzgen.run_mode(_fake_engine(leak=True), s)["mass_error"] is not None
    assert fuzzgen.run_pair(_fake_engine(leak=True), 0, scen=s)["failures"].keys() == {"mass_broken"}


# --- the engine on the fuzz slices ----------------------------------------------------------------

#: The share of the scenarios that exact runs to the end which float may still refuse.
FLOAT_REFUSALS = 0.05

@pytest.mark.slow
@pytest.mark.parametrize("which", SLICES)
def test_no_hangs(which):
    """No run stalls: never more than 200 events at one time, and every run returns within its
    wall-clock budget."""
    bad = [r for r in results(which) if {"hang", "slow"} & {r["exact"]["status"], r["float"]["status"]}]
    assert not bad, failures(which, bad, lambda r: r["exact"]["message"] or r["float"]["message"])


@pytest.mark.parametrize("which", SLICES)
def test_no_internal_errors(which):
    """A valid scenario never raises anything but UnsupportedRegimeError, exact or float."""
    bad = [r for r in results(which) if "internal" in (r["exact"]["status"], r["float"]["status"])]
    msg = lambda r: r["exact"]["message"] if r["exact"]["status"] == "internal" else r["float"]["message"]  # noqa: E731
    assert not bad, failures(which, bad, msg)


@pytest.mark.parametrize("which", SLICES)
def test_exact_mass_balance(which):
    """Exact runs keep mass() + outflow() - mass(t=0) == inflow_mass() as rationals."""
    bad = [r for r in results(which) if "mass_broken" in r["failures"]]
    assert not bad, failures(which, bad, lambda r: r["failures"]["mass_broken"])


@pytest.mark.parametrize("which", SLICES)
def test_float_completes_what_exact_completes(which):
    """Where the exact run reaches its horizon or event cap, the float run almost always does too.

    The goal is every one; today a few near-critical runs still part from the exact event order
    within rounding and meet a regime-B tail the laws do not cover (``FLOAT_REFUSALS``).
    """
    done = [r for r in results(which) if r["exact"]["status"] == "ok"]
    bad = [r for r in done if "float_refuses" in r["failures"]]
    assert len(bad) <= max(2, FLOAT_REFUSALS * len(done)), failures(which, bad, lambda r: r["failures"]["float_refuses"])


@pytest.mark.parametrize("which", SLICES)
def test_float_profiles_match_exact(which):
    """Float profiles r and h lie within 1e-9 relative L1 of the exact ones at the same time (r's
    distance relative to the size of its terms, r + k h, as float r is computed from them)."""
    bad = [r for r in results(which) if "float_mismatch" in r["failures"]]
    assert not bad, failures(which, bad, lambda r: r["failures"]["float_mismatch"])
    both = [r for r in results(which) if r["rel_r"] is not None]
    assert all(math.isfinite(r["rel_r"]) and math.isfinite(r["rel_h"]) for r in both)


def test_most_scenarios_run():
    """The laws cover almost every valid scenario: at least 9 in 10 of the fixed slice's exact runs
    end ok (what is left is mostly a second square root, which float mode runs)."""
    ok = sum(r["exact"]["status"] == "ok" for r in results("fixed"))
    assert ok >= 0.9 * len(FIXED), f"{ok} of {len(FIXED)} exact runs ok"
