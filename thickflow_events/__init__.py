"""thickflow_events: exact event-driven solutions of the thick-flow sandpile equations.

>>> from fractions import Fraction
>>> import thickflow_events as tfe
>>> model = tfe.ThickFlow(v=Fraction(3, 10), v_u=1, theta_f=Fraction(1, 2))
>>> sim = tfe.Simulation(model, r0=1)
>>> [ev.time for ev in sim.run_until(Fraction(30))]
[Fraction(26, 3), Fraction(169, 15), Fraction(143, 5)]

The physics lives in ``thickflow_events.laws``; the paper's closed forms, used only as an oracle
by the tests, in ``thickflow_events.analytic``.
"""

from typing import TYPE_CHECKING, Any

from .events import Event, EventKind
from .errors import InvariantError, UnsupportedRegimeError
from .far import ClosedWall, OpenEdge
from .model import ThickFlow
from .observe import record
from .sweep import sweep

if TYPE_CHECKING:
    from .checks import check_invariants
    from .engine import Simulation
    from .piecewise import PiecewiseLinear

# The engine, its checks and PiecewiseLinear import numpy; they load on first use, so that the
# command line (``thickflow --help``) starts without it.
_LAZY = {"Simulation": ".engine", "PiecewiseLinear": ".piecewise", "check_invariants": ".checks"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib
        value = getattr(importlib.import_module(_LAZY[name], __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list:
    return sorted(set(globals()) | set(_LAZY))

__all__ = [
    "ThickFlow",
    "Simulation",
    "Event",
    "EventKind",
    "PiecewiseLinear",
    "UnsupportedRegimeError",
    "InvariantError",
    "check_invariants",
    "sweep",
    "record",
    "OpenEdge",
    "ClosedWall",
]

__version__ = "0.1.0"
