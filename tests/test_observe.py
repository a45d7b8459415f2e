"""Streaming observables, and the long-time laws of docs/model.md §4 over a long exact run."""

import math
from fractions import Fraction as F

import numpy as np
import pytest

import thickflow_events as tfe
from thickflow_events.analytic import PouringSolution

from helpers import PAPER


def test_stride_sampling_is_exact_and_matches_the_closed_forms():
    """record(..., every=2) samples after every wall event: times t_2m and heights h(0, t_2m) exactly."""
    sim = tfe.Simulation(PAPER, r0=1)
    sol = PouringSolution.from_model(PAPER, 1)
    out = tfe.record(sim, events=40, every=2)
    assert out["time"].dtype == object and len(out["time"]) == 20
    assert list(out["time"]) == [sol.event_time(2 * m) for m in range(1, 21)]
    assert list(out["h_wall"]) == [sol.wall_height(m) for m in range(1, 21)]
    assert list(out["slope_wall"]) == [sol.slope(m + 1) for m in range(1, 21)]
    assert list(out["mass"]) == [sol.mass(t) for t in out["time"]]


def test_log_sampling_and_float_arrays():
    """per_decade gives log-spaced samples; a float run returns float64 arrays."""
    sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0)
    out = tfe.record(sim, events=10**4, per_decade=4)
    idx = out["index"]
    assert out["front"].dtype == np.float64 and idx[0] == 1 and idx[-1] <= 10**4
    ratios = idx[5:] / idx[4:-1]
    assert 13 <= len(idx) <= 20 and np.all(ratios > 1.3) and np.all(ratios < 2.2)


def test_until_samples_the_end():
    """record(..., until=T) runs to T and samples there too."""
    sim = tfe.Simulation(PAPER, r0=1)
    out = tfe.record(sim, until=F(100), every=1000)
    assert list(out["time"]) == [F(100)] and sim.time == 100


@pytest.mark.parametrize("kw", [dict(), dict(events=5, until=F(1)), dict(events=5, every=0),
                                dict(events=5, per_decade=0), dict(events=5, observables=("nope",))])
def test_bad_arguments_are_value_errors(kw):
    """record refuses missing or conflicting spans, bad strides and unknown observables."""
    with pytest.raises(ValueError):
        tfe.record(tfe.Simulation(PAPER, r0=1), **kw)


@pytest.mark.slow
def test_long_time_laws_over_a_hundred_thousand_periods():
    """Over 10^5 exact periods theta_f - theta ~ (v/v_u) sqrt(r0/(2 v theta_f t)) theta_f and x ~ -sqrt(2 v r0 t/theta_f)."""
    v, v_u, theta_f, r0 = PAPER.v, PAPER.v_u, PAPER.theta_f, F(1)
    sim = tfe.Simulation(PAPER, r0=r0)
    out = tfe.record(sim, events=2 * 10**5, every=20, observables=("index", "time", "front", "slope_wall"))
    even = [i for i, n in enumerate(out["index"]) if n in (20, 200, 2000, 20000, 200000)]
    assert len(even) == 5
    deficit_err, front_err = [], []
    for i in even:
        t = float(out["time"][i])
        predicted = (float(v / v_u) * math.sqrt(float(r0) / (2 * float(v * theta_f) * t))) * float(theta_f)
        deficit_err.append(abs(float(theta_f - out["slope_wall"][i]) / predicted - 1))
        front_err.append(abs(float(out["front"][i]) / -math.sqrt(2 * float(v * r0) * t / float(theta_f)) - 1))
    assert deficit_err[-1] < 1e-4 and front_err[-1] < 1e-4
    assert deficit_err == sorted(deficit_err, reverse=True)      # the laws get better with time
    assert front_err[-1] < front_err[0] / 100
    assert sim.time == PouringSolution(v, v_u, theta_f, r0).event_time(2 * 10**5)
