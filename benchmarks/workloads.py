"""Workloads of the benchmark suite: the paper's problem, a closed cell, a pile of terraces, long
runs, and the memory probe.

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

# The closed cell: a wall at x = -CELL_WIDTH (tfe.ClosedWall), the paper's model and inflow.
CELL_WIDTH = 2
CELL_SETTLE_PERIODS = 10      # the state after this many cell periods is the reference of the periodicity law
CELL_SAMPLES = 201            # points of [-CELL_WIDTH, 0] where r and h are compared
CELL_PHASE = Fraction(1, 3)   # the runs stop at (k + CELL_PHASE) cell periods, away from the events


def paper_problem(mode: str, sim_options=None, **model_options):
    """``(simulation, closed-form solution)`` of the paper's problem.

    ``mode`` is 'exact' (Fractions), 'float', or 'gmpy2' (exact, ``ThickFlow(..., backend="gmpy2")``).
    """
    if mode == "gmpy2":
        mode, model_options = "exact", {**model_options, "backend": "gmpy2"}
    v, v_u, theta_f, r0 = EXACT_PARAMS if mode == "exact" else FLOAT_PARAMS
    sim = tfe.Simulation(tfe.ThickFlow(v, v_u, theta_f, **model_options), r0=r0, **(sim_options or {}))
    return sim, PouringSolution(v, v_u, theta_f, r0)


def terraces(n: int = 100):
    """A pile of ``n`` flat terraces, as exact points ``[(x, h), ...]`` ascending in x, ending at x = 0.

    Each terrace is 1 long and flat; consecutive terraces are joined by a riser 1/2 long at slope
    theta_f / 2, so the pile climbs theta_f / 4 per riser toward the wall. The foot is at
    x = -(n + (n - 1) / 2), at height 0 (the floor stays flat at 0 left of it).
    """
    theta_f = EXACT_PARAMS[2]
    riser, tread = Fraction(1, 2), Fraction(1)
    x, h = Fraction(0), (n - 1) * riser * theta_f / 2
    points = [(x, h)]
    for i in range(n):
        x -= tread
        points.append((x, h))
        if i < n - 1:
            x -= riser
            h -= riser * theta_f / 2
            points.append((x, h))
    return points[::-1]


def as_model_numbers(points, mode: str):
    """Exact pile points as the run's numbers: floats for the float model, unchanged otherwise."""
    return [(float(x), float(h)) for x, h in points] if mode == "float" else list(points)


def cell_options():
    """The ``tfe.Simulation`` options of the closed cell: ``far=tfe.ClosedWall(at=-CELL_WIDTH)``."""
    return {"far": tfe.ClosedWall(at=-CELL_WIDTH)}


class Unsupported(RuntimeError):
    """``tfe.UnsupportedRegimeError`` raised part way through a workload, with how far the run got."""

    def __init__(self, sim, exc):
        self.events = sim.event_count
        self.time = sim.time
        self.message = str(exc)
        super().__init__(f"UnsupportedRegimeError after {sim.event_count:,} events (t = {sim.time}): {exc}")

    def as_dict(self):
        return {"events": self.events, "time": str(self.time), "message": self.message}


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

    Raises QueueEmpty if the queue runs empty first, and Unsupported if the engine raises
    ``tfe.UnsupportedRegimeError``.
    """
    step = sim.step
    ev = None
    try:
        for _ in range(n):
            ev = step()
            if ev is None:
                raise QueueEmpty(sim)
    except tfe.UnsupportedRegimeError as exc:
        raise Unsupported(sim, exc) from exc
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


def long_run(mode: str, periods: int, checkpoints: bool = True, sim_options=None) -> dict:
    """Run ``periods`` periods (2 * periods events) with no history, timing it.

    Returns the wall time, the rate, the comparison with the closed forms at the end and at every
    power of ten of periods on the way (those comparisons are not timed), and the peak RSS. If the
    queue runs empty early, ``ended_early`` says where; if the engine raises
    ``UnsupportedRegimeError``, ``unsupported`` does; either way the figures are for the events done.
    ``sim_options`` go to ``tfe.Simulation`` (``{"fast": False}``: the general path).
    """
    sim, sol = paper_problem(mode, sim_options)
    events = 2 * periods
    marks = [2 * 10**k for k in range(1, 20) if 2 * 10**k < events] if checkpoints else []
    done, wall, seen, ended, unsupported = 0, 0.0, [], None, None
    for target in marks + [events]:
        t0 = time.perf_counter()
        try:
            advance(sim, target - done)
        except QueueEmpty as exc:
            ended = {"events": exc.events, "time": str(exc.time), "message": str(exc)}
            target = exc.events
        except Unsupported as exc:
            unsupported = exc.as_dict()
            target = exc.events
        wall += time.perf_counter() - t0
        if target:
            try:
                seen.append({"events": target, "wall_s": wall, **compare(sim, sol, target)})
            except Exception as exc:             # the state an unsupported step left may not evaluate
                if unsupported is None:
                    raise
                seen.append({"events": target, "wall_s": wall, "n": target, "ok": False,
                             "compare_failed": f"{type(exc).__name__}: {exc}"})
        done = target
        if ended or unsupported:
            break
    if mode != "float" and seen and not seen[-1]["ok"] and unsupported is None:
        raise AssertionError(f"exact run differs from the closed forms at t_{done}: {seen[-1]}")
    return {
        "mode": mode, "periods": periods, "requested_events": events, "events": done, "wall_s": wall,
        "rate": done / wall if wall else None, "ended_early": ended, "unsupported": unsupported,
        "general": bool(sim_options and sim_options.get("fast") is False),
        "end": seen[-1] if seen else None, "checkpoints": seen[:-1],
        "peak_rss_mb": peak_rss_mb(),
        "ru_maxrss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,   # KiB on Linux
    }


def cell_state(sim, xs):
    """r and h of the run at the sample points ``xs`` (a numpy float array)."""
    import numpy as np
    return np.asarray(sim.r(xs), dtype=float), np.asarray(sim.h(xs), dtype=float)


def cell_run(mode: str, periods: int) -> dict:
    """The closed cell for ``periods`` cell periods P = ``sim.cell_period``, one ``run_until`` per period.

    The run stops at t_k = (k + CELL_PHASE) P: the cell has events at whole periods and at L/v
    after them, and a float state taken at an event's time is on either side of it (a step of h
    arriving at the wall changes h(0) at once), so the stops are a third of a period away. The state
    at t_k for k = CELL_SETTLE_PERIODS is the reference; at every power of ten of periods and at the
    end, r and h at CELL_SAMPLES points of [-L, 0] are compared with the periodicity law
    r(t + n P) = r(t), h(t + n P) = h(t) + n v r0 P / L (not timed): the largest differences,
    relative to max |r| and max |h|. ``unsupported`` says where the run stopped, if the engine
    raised ``UnsupportedRegimeError``.
    """
    import numpy as np
    sim, _ = paper_problem(mode, cell_options())
    P, v, L = sim.cell_period, sim.model.v, CELL_WIDTH
    r0 = FLOAT_PARAMS[3] if mode == "float" else EXACT_PARAMS[3]
    xs = np.linspace(-float(L), 0.0, CELL_SAMPLES)
    k0 = min(CELL_SETTLE_PERIODS, periods)
    marks = sorted({10**j for j in range(1, 20) if k0 < 10**j < periods} | {periods})
    wall, seen, unsupported, k = 0.0, [], None, 0
    ref = None
    run_until = sim.run_until
    phase = CELL_PHASE if sim.model.exact else float(CELL_PHASE)
    for target in [k0] + marks:
        t0 = time.perf_counter()
        try:
            while k < target:
                run_until((k + 1 + phase) * P)
                k += 1
        except tfe.UnsupportedRegimeError as exc:
            unsupported = Unsupported(sim, exc).as_dict()
        wall += time.perf_counter() - t0
        if unsupported:
            break
        r, h = cell_state(sim, xs)
        if ref is None:
            ref = (r, h)
            continue
        rise = float((k - k0) * v * r0 * P / L)
        r_err = float(np.max(np.abs(r - ref[0]))) / max(float(np.max(np.abs(r))), 1e-300)
        h_err = float(np.max(np.abs(h - (ref[1] + rise)))) / max(float(np.max(np.abs(h))), 1e-300)
        seen.append({"periods": k, "events": sim.event_count, "wall_s": wall, "time": str(sim.time),
                     "rel_err": {"r": r_err, "h": h_err},
                     "ok": r_err <= FLOAT_RTOL and h_err <= FLOAT_RTOL})
    return {"mode": mode, "periods": periods, "done_periods": k, "events": sim.event_count,
            "wall_s": wall, "rate": sim.event_count / wall if wall else None, "cell_period": str(P),
            "reference_periods": k0, "finished": unsupported is None and k == periods,
            "unsupported": unsupported, "end": seen[-1] if seen else None, "checkpoints": seen[:-1],
            "peak_rss_mb": peak_rss_mb()}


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


WORKLOADS = {
    "long": long_run,
    "long-general": lambda mode, periods: long_run(mode, periods, sim_options={"fast": False}),
    "cell": cell_run,
    "trace": traced_run,
}


def main(argv):
    """``workloads.py long|long-general|cell|trace exact|float|gmpy2 PERIODS``: run one workload, print its JSON."""
    what, mode, periods = argv[0], argv[1], int(argv[2])
    print(json.dumps(WORKLOADS[what](mode, periods)))


if __name__ == "__main__":
    main(sys.argv[1:])
