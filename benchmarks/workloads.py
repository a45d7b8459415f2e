"""Workloads of the benchmark suite: the paper's problem, long runs, and the memory probe.

Everything here uses the public API of ``thickflow_events`` only. The long runs and the
tracemalloc probe run in a fresh subprocess (``python benchmarks/workloads.py ...``), so that
their peak RSS (``resource.getrusage``) and their heap belong to that run alone; the
subprocess prints one JSON line on stdout.
"""

from __future__ import annotations

import json
import os
import resource
import sys
import time
from fractions import Fraction

# The checkout to benchmark: the one this file lives in, or $THICKFLOW_BENCH_REPO (run.py --repo).
REPO = os.path.abspath(os.environ.get("THICKFLOW_BENCH_REPO")
                       or os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, REPO)

import thickflow_events as tfe                          # noqa: E402
from thickflow_events.analytic import PouringSolution   # noqa: E402

# The paper's figure: v = 3/10, v_u = 1, theta_f = 1/2, r0 = 1.
EXACT_PARAMS = (Fraction(3, 10), Fraction(1), Fraction(1, 2), Fraction(1))
FLOAT_PARAMS = (0.3, 1.0, 0.5, 1.0)
FLOAT_RTOL = 1e-9


def paper_problem(mode: str, sim_options=None, **model_options):
    """``(simulation, closed-form solution)`` of the paper's problem.

    ``mode`` is 'exact' (Fractions), 'float', or 'gmpy2' (exact, ``ThickFlow(..., backend="gmpy2")``).
    """
    if mode == "gmpy2":
        mode, model_options = "exact", {**model_options, "backend": "gmpy2"}
    v, v_u, theta_f, r0 = EXACT_PARAMS if mode == "exact" else FLOAT_PARAMS
    sim = tfe.Simulation(tfe.ThickFlow(v, v_u, theta_f, **model_options), r0=r0, **(sim_options or {}))
    return sim, PouringSolution(v, v_u, theta_f, r0)


def as_fraction(q):
    """A rational of any exact backend (Fraction, gmpy2.mpq, int) as a Fraction, through its 'p/q' text."""
    return Fraction(str(q))


class QueueEmpty(RuntimeError):
    """The event queue ran empty: the paper's problem never ends, so this is an engine bug."""

    def __init__(self, sim):
        self.events = sim.event_count
        self.time = sim.time
        super().__init__(f"the event queue ran empty after {sim.event_count:,} events (t = {sim.time}); "
                         f"the paper's problem has an event at every t_n, so this is an engine bug")


def advance(sim, n: int):
    """Process n events one by one with ``sim.step()``, keeping none of them; return the last.

    Raises QueueEmpty if the queue runs empty first.
    """
    step = sim.step
    ev = None
    for _ in range(n):
        ev = step()
        if ev is None:
            raise QueueEmpty(sim)
    return ev


def rel_err(a, b) -> float:
    """|a - b| / |b| as a float (|a - b| when b == 0)."""
    d = abs(float(a) - float(b))
    return d / abs(float(b)) if b != 0 else d


def compare(sim, sol, n: int) -> dict:
    """Compare the run, which has just processed event n, with the closed forms at t_n.

    Exact mode: equality of the time, the front and h(0) (also against wall_height(n/2) for even n,
    the wall events). Float mode: the relative errors, and whether each is within FLOAT_RTOL.
    """
    t, t_n = sim.time, sol.event_time(n)
    zero = 0 * t
    front, h0 = sim.front, sim.h(zero)
    out = {"n": n, "time": str(t)}
    if sim.model.exact:
        t, front, h0, zero = (as_fraction(q) for q in (t, front, h0, zero))
        out["equal"] = {
            "time": t == t_n,
            "front": front == sol.front(t),
            "h(0)": h0 == sol.h(zero, t) and (n % 2 or h0 == sol.wall_height(n // 2)),
        }
        out["ok"] = all(out["equal"].values())
    else:
        out["rel_err"] = {
            "time": rel_err(t, t_n),
            "front": rel_err(front, sol.front(t_n)),
            "h(0)": rel_err(h0, sol.h(zero, t_n)),
        }
        out["ok"] = all(e <= FLOAT_RTOL for e in out["rel_err"].values())
    return out


def peak_rss_mb():
    """Peak RSS of this process in MB: VmHWM from /proc/self/status, else getrusage's ru_maxrss.

    VmHWM belongs to the address space made by exec, so it is this run's own peak. On Linux
    ru_maxrss survives exec: in a child of a big parent it starts at the parent's RSS at fork time.
    """
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1]) / 1024          # kB
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024   # KiB on Linux


def long_run(mode: str, periods: int, checkpoints: bool = True) -> dict:
    """Run ``periods`` periods (2 * periods events) with no history, timing it.

    Returns the wall time, the rate, the comparison with the closed forms at the end and at every
    power of ten of periods on the way (those comparisons are not timed), and the peak RSS. If the
    queue runs empty early, ``ended_early`` says where, and the figures are for the events done.
    """
    sim, sol = paper_problem(mode)
    events = 2 * periods
    marks = [2 * 10**k for k in range(1, 20) if 2 * 10**k < events] if checkpoints else []
    done, wall, seen, ended = 0, 0.0, [], None
    for target in marks + [events]:
        t0 = time.perf_counter()
        try:
            advance(sim, target - done)
        except QueueEmpty as exc:
            ended = {"events": exc.events, "time": str(exc.time), "message": str(exc)}
            target = exc.events
        wall += time.perf_counter() - t0
        if target:
            seen.append({"events": target, "wall_s": wall, **compare(sim, sol, target)})
        done = target
        if ended:
            break
    if mode != "float" and seen and not seen[-1]["ok"]:
        raise AssertionError(f"exact run differs from the closed forms at t_{done}: {seen[-1]}")
    return {
        "mode": mode, "periods": periods, "requested_events": events, "events": done, "wall_s": wall,
        "rate": done / wall if wall else None, "ended_early": ended,
        "end": seen[-1] if seen else None, "checkpoints": seen[:-1],
        "peak_rss_mb": peak_rss_mb(),
        "ru_maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,   # KiB on Linux
    }


def traced_run(mode: str, periods: int) -> dict:
    """Peak and final Python heap (tracemalloc) of building the problem and running ``periods`` periods."""
    import tracemalloc

    tracemalloc.start()
    sim, _ = paper_problem(mode)
    built = tracemalloc.get_traced_memory()[0]
    ended = None
    try:
        advance(sim, 2 * periods)
    except QueueEmpty as exc:
        ended = {"events": exc.events, "message": str(exc)}
    current, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return {"mode": mode, "periods": periods, "events": sim.event_count, "ended_early": ended,
            "after_build_kb": built / 1024, "current_kb": current / 1024, "peak_kb": peak / 1024}


def main(argv):
    """``workloads.py long|trace exact|float|gmpy2 PERIODS``: run one workload, print its JSON."""
    what, mode, periods = argv[0], argv[1], int(argv[2])
    result = (long_run if what == "long" else traced_run)(mode, periods)
    print(json.dumps(result))


if __name__ == "__main__":
    main(sys.argv[1:])
