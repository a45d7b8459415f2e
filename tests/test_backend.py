"""The optional gmpy2 backend gives exactly the rationals of the fractions backend."""

import importlib.util
from fractions import Fraction as F

import pytest

import thickflow_events as tfe

from helpers import PAPER

HAVE_GMPY2 = importlib.util.find_spec("gmpy2") is not None
SCENARIOS = [dict(r0=1), dict(r0=1, pile=[(-4, 0), (0, 2)]),
             dict(inflow=[(0, 1), (15, 1), (15, F(1, 5))]),
             dict(inflow=[(0, 1), (20, 1), (20, 0), (40, 0), (40, 1)])]


def test_gmpy2_backend_gives_identical_rationals_or_a_clear_error():
    """With gmpy2 installed, every event and profile equals the fractions run; without it, the error says how to install it."""
    if not HAVE_GMPY2:
        with pytest.raises(ImportError, match=r"thickflow_events\[fast\]"):
            tfe.ThickFlow(F(3, 10), 1, F(1, 2), backend="gmpy2")
        return
    import gmpy2
    for kw in SCENARIOS:
        a = tfe.Simulation(PAPER, **kw)
        b = tfe.Simulation(tfe.ThickFlow(F(3, 10), 1, F(1, 2), backend="gmpy2"), **kw)
        ea, eb = a.run_events(60), b.run_events(60)
        assert ea == eb and all(isinstance(e.time, gmpy2.mpq) for e in eb)
        assert [F(e.time) for e in eb] == [e.time for e in ea]
        assert a.profiles() == b.profiles() and a.mass() == b.mass()
        c = tfe.Simulation.from_json(b.to_json())                 # checkpoints keep the backend
        assert c.model.backend == "gmpy2" and c.run_events(10) == b.run_events(10) == a.run_events(10)


def test_unknown_backend_is_a_value_error():
    """backend= takes 'fractions' or 'gmpy2' only."""
    with pytest.raises(ValueError, match="backend must be"):
        tfe.ThickFlow(F(3, 10), 1, F(1, 2), backend="decimal")
