"""The benchmark suite of thickflow_events: ``python benchmarks/run.py [--quick] [--only NAMES] ...``.

It prints the machine, then each figure with its target and PASS or MISS (a miss never fails
the process), then a summary. Every workload is the paper's problem (v = 3/10, v_u = 1,
theta_f = 1/2, r0 = 1; float mode ``ThickFlow(0.3, 1.0, 0.5)``, r0 = 1.0), in the open, in a
closed cell or over a pile of terraces, driven through the public API only. The exit status is 1 only for a failed correctness check (an exact run that
disagrees with the closed forms, an event queue that runs empty) or a crashed section; a missed
target never fails the process.

Sections (``--only`` takes a comma-separated list of these names):

  float    1. float-mode events/s
  exact    2. exact-mode (Fraction) events/s
  general  1b. the same with Simulation(..., fast=False), the general queue-driven path
  ratios   7. microseconds per event of the general path, a closed cell and a pile of 100 terraces,
              against the paper's problem on the default path, in one process
  long     3. 10^6 periods (2*10^6 events): wall time, float and exact, checked against the closed forms
  long-general
           3b. float: 10^7 periods on the general path against the closed forms, and 10^6 periods
              of a closed cell against its periodicity law
  memory   4. peak memory of a short against a long run (no history): it must not grow
  gmpy2    5. the optional gmpy2 backend, if gmpy2 and ThickFlow(..., backend=) both exist:
              speed-up, identical event times, and its 10^6-period run
  grid     6. side by side with the finite-volume grid solver of tests/grid_solver.py
  profile  cProfile of 2*10^4 events, exact and float (and fast=False): the top 10 by own and cumulative time
  cli      8. the command line: CPU of `thickflow run --float --events N --format csv -o FILE` against a
              plain sim.step() loop over the same events, each in a fresh process; `thickflow --help`
"""

from __future__ import annotations

import argparse
import cProfile
import datetime
import hashlib
import importlib.util
import inspect
import json
import os
import platform
import pstats
import subprocess
import sys
import time
import traceback
from fractions import Fraction

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

SECTIONS = ["float", "exact", "general", "ratios", "long", "long-general", "memory", "gmpy2", "grid", "profile",
            "cli"]

# Sizes: (default, --quick). --periods overrides the long-run length.
SIZES = {
    "float_warmup": (10_000, 1_000), "float_events": (200_000, 20_000),
    "exact_warmup": (10_000, 500), "exact_events": (50_000, 2_000),
    "cli_events": (200_000, 20_000),      # the command line's csv export against a step() loop
    "periods": (10**6, 10**3),            # the long run (figure 3); its targets are for 10^6 periods
    "extrapolate_from": (10**5, 10**3),   # the run measured when the long run would exceed --budget
    "mem_small": (10**4, 10**2),          # the short run of figure 4
    "trace_float": ((10**4, 10**5), (10**2, 10**3)),   # tracemalloc: short and long run, periods
    "trace_exact": ((10**3, 10**4), (10**2, 10**3)),
    "repeats": (3, 1),
    "general_warmup": (1_000, 200), "general_events": (20_000, 1_000),
    "gmpy2_events": (20_000, 2_000),
    "grid_cap": (16_000, 2_000), "grid_budget": (120.0, 20.0),
    "profile_events": (20_000, 2_000),
    # figure 7: events timed per run (after ratio_warmup events, except on the pile), and the pile
    "ratio_warmup": (1_000, 200), "ratio_exact_events": (20_000, 2_000), "ratio_float_events": (100_000, 10_000),
    "ratio_pile_events": (2_500, 500), "ratio_terraces": (100, 100),
    # figure 3b: the lengths (--periods overrides both), and the runs measured when over --budget
    "general_periods": (10**7, 10**3), "general_extrapolate_from": (10**6, 10**3),
    "cell_periods": (10**6, 10**3), "cell_extrapolate_from": (10**5, 10**3),
}

TARGET_PERIODS = 10**6
TARGETS = {"float_rate": 300_000, "exact_rate": 40_000, "float_long_s": 10.0, "exact_long_s": 60.0}
# figure 7: microseconds per event against the paper's problem on the default path, at most
RATIO_TARGETS = {("general", "exact"): 2.0, ("general", "float"): 2.0,
                 ("cell", "exact"): 2.0, ("cell", "float"): 3.0, ("terraces", "float"): 15.0}
GENERAL_TARGET_PERIODS, CELL_TARGET_PERIODS = 10**7, 10**6     # figure 3b
MEMORY_GROWTH_LIMIT = 1.10        # figure 4 passes when long/short peak <= this
MEMORY_SLACK_KB = 64              # ... or the long run's heap peak is within this of the short one's


# --- reporting -------------------------------------------------------------------------------

class Report:
    """Collects the figures, the PASS/MISS verdicts and the correctness failures."""

    def __init__(self):
        self.results: dict = {}
        self.verdicts: list = []          # (figure, text, "PASS" | "MISS" | "FAIL" | "N/A")
        self.failures: list = []

    def section(self, title):
        print(f"\n== {title} ==", flush=True)

    def line(self, text=""):
        print(f"  {text}", flush=True)

    def target(self, figure, text, passed):
        verdict = "PASS" if passed else "MISS"
        self.verdicts.append((figure, text, verdict))
        self.line(f"{text}: {verdict}")

    def check(self, figure, text, ok):
        """A correctness check (not a performance target): a FAIL makes the exit status 1."""
        verdict = "OK" if ok else "FAIL"
        self.verdicts.append((figure, text, verdict))
        if not ok:
            self.failures.append(f"{figure}: {text}")
        self.line(f"{text}: {verdict}")

    def unsupported(self, figure, text, info):
        """A figure whose run stopped on ``UnsupportedRegimeError``: FAIL-TO-RUN, not a crash of the suite.

        ``info`` is ``{"events", "time", "message"}``. It is a missed figure, not a failed check: the
        exit status stays 0.
        """
        self.note(figure, f"{text}: UnsupportedRegimeError after {info['events']:,} events "
                          f"(t = {info['time']}): {info['message'].splitlines()[0] if info['message'] else ''}",
                  "FAIL-TO-RUN")

    def note(self, figure, text, verdict="N/A"):
        self.verdicts.append((figure, text, verdict))
        self.line(f"{text}: {verdict}")

    def summary(self):
        self.section("summary")
        for figure, text, verdict in self.verdicts:
            self.line(f"[{verdict:4}] {figure}: {text}")
        if self.failures:
            self.line(f"{len(self.failures)} correctness failure(s): exit status 1")


def fmt_rate(x):
    return f"{x:,.0f} events/s"


def fmt_periods(events):
    """Events as periods (two events each): 2001 -> '1,000.5'."""
    return f"{events // 2:,}" + (".5" if events % 2 else "")


def fmt_count(n):
    """A power of ten as '10^k', any other count with thousands separators."""
    k = len(str(n)) - 1
    return f"10^{k}" if n == 10**k and k > 1 else f"{n:,}"


def fmt_s(x):
    return f"{x:,.2f} s" if x < 100 else f"{x:,.0f} s ({x / 60:.1f} min)"


# --- the machine ---------------------------------------------------------------------------------

def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.lower().startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown"


def package_fingerprint(repo):
    """HEAD commit, the package files that differ from it, and a hash of the package sources.

    Read-only: ``git rev-parse`` and ``git ls-tree`` only; the working files are hashed here as
    git blobs and compared with HEAD's.
    """
    pkg = os.path.join(repo, "thickflow_events")
    digest, blobs = hashlib.sha256(), {}
    for name in sorted(os.listdir(pkg)):
        if name.endswith(".py"):
            with open(os.path.join(pkg, name), "rb") as f:
                data = f.read()
            digest.update(name.encode() + b"\0" + data)
            blobs[name] = hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()
    out = {"sources_sha256": digest.hexdigest()[:16], "head": None, "modified": None, "blobs": blobs}
    try:
        run = lambda *a: subprocess.run(["git", "-C", repo, *a], capture_output=True, text=True,  # noqa: E731
                                        check=True, timeout=10).stdout
        out["head"] = run("rev-parse", "--short", "HEAD").strip()
        tree = {}
        for row in run("ls-tree", "HEAD", "thickflow_events/").splitlines():
            meta, path = row.split("\t", 1)
            tree[os.path.basename(path)] = meta.split()[2]
        out["modified"] = sorted(n for n, b in blobs.items() if tree.get(n) != b)
    except (OSError, subprocess.SubprocessError, IndexError):
        pass
    return out


def sec_machine(rep, args, cfg):
    import numpy
    info = {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "platform.processor()": platform.processor() or "(empty)",
        "platform.machine()": platform.machine(),
        "python": f"{platform.python_implementation()} {platform.python_version()}",
        "cpu model": cpu_model(),
        "cores": f"{os.cpu_count()} (usable by this process: {len(os.sched_getaffinity(0))})"
        if hasattr(os, "sched_getaffinity") else str(os.cpu_count()),
        "numpy": numpy.__version__,
        "platform": platform.platform(),
        "load average": " ".join(f"{x:.2f}" for x in os.getloadavg()) + " (1, 5, 15 min; other work on the machine skews timings)",
    }
    fp = package_fingerprint(args.repo)
    info["package"] = (f"{args.repo}: HEAD {fp['head']}, sources sha256 {fp['sources_sha256']}, "
                       f"modified since HEAD: {', '.join(fp['modified']) if fp['modified'] else 'none'}"
                       if fp["modified"] is not None else f"{args.repo}: sources sha256 {fp['sources_sha256']}")
    info["sizes"] = "quick" if args.quick else "default"
    info["fingerprint"] = fp
    rep.section("machine")
    for k, v in info.items():
        if k != "fingerprint":
            rep.line(f"{k:22} {v}")
    rep.results["machine"] = info


# --- 1, 2. events per second ---------------------------------------------------------------------

def measure_rate(mode, warmup, n, how="run_events", sim_options=None):
    """Events/s of n events after ``warmup`` events on the paper's problem, through ``how``.

    ``how`` is "run_events" (``sim.run_events(n)``, which returns the list of the n events) or
    "step" (a loop of ``sim.step()``, keeping none). ``sim_options`` go to ``tfe.Simulation`` (a
    pile, a far boundary, ``fast=False``). If the queue runs empty early (an engine bug: the
    problem never ends), the rate is over the events done and ``ended_at`` says where. If the
    engine raises ``UnsupportedRegimeError`` (in the warm-up or later), ``unsupported`` gives the
    events processed before it, the time and the message, and the rate is over the events timed.
    """
    import thickflow_events as tfe
    from workloads import QueueEmpty, Unsupported, advance, paper_problem
    sim, done, dt, unsupported = None, 0, 0.0, None
    try:
        sim, _ = paper_problem(mode, sim_options)
        sim.run_events(warmup)
        t0 = time.perf_counter()
        try:
            if how == "run_events":
                done = len(sim.run_events(n))
            else:
                advance(sim, n)
                done = n
        except QueueEmpty:
            done = sim.event_count - warmup
        finally:
            dt = time.perf_counter() - t0
    except tfe.UnsupportedRegimeError as exc:          # from building the simulation, or run_events
        unsupported = (Unsupported(sim, exc).as_dict() if sim is not None
                       else {"events": 0, "time": "0 (building the simulation)", "message": str(exc)})
    except Unsupported as exc:                          # from a step() loop
        unsupported = exc.as_dict()
    if unsupported:
        done = max(0, sim.event_count - warmup) if sim is not None else 0
    ended = sim.event_count if done < n and not unsupported else None
    return {"mode": mode, "how": how, "warmup": warmup, "events": done, "requested": n, "seconds": dt,
            "rate": done / dt if done and dt else float("nan"), "ended_at": ended, "unsupported": unsupported,
            "front_end": None if unsupported or sim.front is None else float(sim.front)}


def best_rates(mode, warmup, n, hows, repeats, sim_options=None):
    """For each way in ``hows``, the best of ``repeats`` fresh measurements (the least disturbed by other
    work on the machine), with all the rates; the ways are interleaved so that a busy spell hits both."""
    runs = {how: [] for how in hows}
    for _ in range(repeats):
        for how in hows:
            runs[how].append(measure_rate(mode, warmup, n, how, sim_options))
    return {how: {**max(rs, key=lambda r: r["rate"]), "all_rates": [r["rate"] for r in rs]}
            for how, rs in runs.items()}


def sec_rate(rep, args, cfg, mode):
    number = "1" if mode == "float" else "2"
    target = TARGETS[f"{mode}_rate"]
    warmup, n, repeats = cfg[f"{mode}_warmup"], cfg[f"{mode}_events"], cfg["repeats"]
    rep.section(f"{number}. {mode} mode events/s (paper's problem)")
    rep.line(f"{n:,} events after a warm-up of {warmup:,}, best of {repeats} fresh runs; "
             f"run_events(n) builds the list of the n events it returns, a step() loop keeps none")
    rep.results[f"{mode}_rate"] = best = best_rates(mode, warmup, n, ("run_events", "step"), repeats)
    for how, label in (("run_events", f"sim.run_events({n})"), ("step", "sim.step() loop")):
        r = best[how]
        if r["unsupported"]:
            rep.unsupported(number, f"{mode} {label}", r["unsupported"])
            continue
        if r["ended_at"] is not None:
            rep.check(number, f"{mode} run goes on: the queue ran EMPTY after {r['ended_at']:,} events "
                              f"(asked {warmup + n:,}); the rate is over the {r['events']:,} done", False)
        spread = ", ".join(f"{x:,.0f}" for x in r["all_rates"])
        rep.target(number, f"{mode} {label}: {fmt_rate(r['rate'])} (runs: {spread}) (target >= {target:,})",
                   r["rate"] >= target)


def has_parameter(callable_, name):
    return name in inspect.signature(callable_).parameters


def sec_general(rep, args, cfg):
    import thickflow_events as tfe
    rep.section("1b. the general path: Simulation(..., fast=False), the queue-driven engine every other problem uses")
    if not has_parameter(tfe.Simulation, "fast"):
        rep.note("1b", f"Simulation has no 'fast' parameter (signature {inspect.signature(tfe.Simulation)}): "
                       f"the default path is the only one")
        return
    warmup, n = cfg["general_warmup"], cfg["general_events"]
    rep.results["general_rate"] = {}
    for mode in ("float", "exact"):
        r = best_rates(mode, warmup, n, ("step",), cfg["repeats"], {"fast": False})["step"]
        r_fast = rep.results.get(f"{mode}_rate", {}).get("step", {}).get("rate")
        rep.results["general_rate"][mode] = r
        if r["unsupported"]:
            rep.unsupported("1b", f"{mode} general path", r["unsupported"])
            continue
        vs = f"; the default (fast) path is x{r_fast / r['rate']:,.1f} faster" if r_fast else ""
        rep.note("1b", f"{mode} general path: {fmt_rate(r['rate'])} over {r['events']:,} events after {warmup:,} "
                       f"(runs: {', '.join(f'{x:,.0f}' for x in r['all_rates'])}); 10^6 periods would take "
                       f"~{fmt_s(2 * TARGET_PERIODS / r['rate'])}{vs}", "INFO")


# --- 3. the long run ---------------------------------------------------------------------------

def run_worker(what, mode, periods, repo):
    """Run ``workloads.py what mode periods`` in a fresh interpreter and return its JSON."""
    env = dict(os.environ, THICKFLOW_BENCH_REPO=repo)
    proc = subprocess.run([sys.executable, os.path.join(HERE, "workloads.py"), what, mode, str(periods)],
                          capture_output=True, text=True, env=env)
    if proc.returncode != 0:
        raise RuntimeError(f"workloads.py {what} {mode} {periods} failed:\n{proc.stderr.strip()}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def plan_length(args, periods, extrapolate_from, rate):
    """``(periods to run, estimated seconds for all)``: all of them if the estimate (two events a
    period at ``rate`` events/s) fits --budget (or --full), else ``extrapolate_from``."""
    estimate = 2 * periods / rate
    if args.full or estimate <= args.budget or periods <= extrapolate_from:
        return periods, estimate
    return extrapolate_from, estimate


def plan_long(rep, args, cfg, mode):
    """How many periods of the long run to really run: all of them if the estimate fits --budget (or --full), else fewer."""
    rate = (rep.results.get("gmpy2", {}).get("rate") if mode == "gmpy2" else
            rep.results.get(f"{mode}_rate", {}).get("step", {}).get("rate"))
    if rate is None:                          # no figure 1/2 this time: a short probe
        rate = measure_rate(mode, 500, 5_000 if mode == "float" else 1_000)["rate"]
    return plan_length(args, cfg["periods"], cfg["extrapolate_from"], rate)


def guarded(rep, figure, what, fn, *args):
    """Run one measurement; a crash is reported as a failed check and the others still run."""
    try:
        fn(*args)
    except Exception as exc:
        traceback.print_exc()
        rep.check(figure, f"{what} crashed: {type(exc).__name__}: {str(exc).splitlines()[-1]}", False)


def sec_long(rep, args, cfg):
    rep.section(f"3. long run: {cfg['periods']:,} periods ({2 * cfg['periods']:,} events), no history")
    rep.line("each run in a fresh subprocess, driven by sim.step(); the checks at powers of ten are not timed")
    rep.results["long"] = {}
    for mode in ("float", "exact"):
        guarded(rep, "3", f"{mode} long run", long_one, rep, args, cfg, mode)


def long_one(rep, args, cfg, mode):
    measured, estimate = plan_long(rep, args, cfg, mode)
    if measured < cfg["periods"]:
        rep.line(f"{mode}: the full run would take ~{fmt_s(estimate)} (> --budget {args.budget:.0f} s): "
                 f"measuring {measured:,} periods and EXTRAPOLATING (use --full for the real run)")
    res = run_worker("long", mode, measured, args.repo)
    rep.results["long"][mode] = res
    print_checkpoints(rep, res)
    done_periods = res["events"] / 2
    if res.get("unsupported"):
        rep.unsupported("3", f"{mode} long run", res["unsupported"])
        return
    if res["ended_early"]:
        rep.check("3", f"{mode} run goes on: the queue ran EMPTY after {res['events']:,} events "
                       f"(t = {res['ended_early']['time']}), {2 * measured:,} asked", False)
    projected = res["wall_s"] * TARGET_PERIODS / done_periods if done_periods else float("inf")
    if done_periods == TARGET_PERIODS:
        how = "measured"
    else:
        how = f"EXTRAPOLATED linearly from {res['events']:,} events ({fmt_s(res['wall_s'])})"
    res["projected_1e6_s"], res["projected_how"] = projected, how
    target = TARGETS[f"{mode}_long_s"]
    rep.target("3", f"{mode} 10^6 periods: {fmt_s(projected)}, {how}; {fmt_rate(res['rate'])} "
                    f"(target <= {target:.0f} s)", projected <= target)
    end = res["end"]
    if mode == "exact":
        eq = ", ".join(f"{k} {'==' if v else '!='}" for k, v in end["equal"].items())
        rep.check("3", f"exact at t_{end['n']:,} = {end['time']}: {eq} closed forms", end["ok"])
    else:
        errs = ", ".join(f"{k} {v:.1e}" for k, v in end["rel_err"].items())
        rep.target("3", f"float at t_{end['n']:,}: relative errors {errs} (target <= 1e-9)", end["ok"])


def print_checkpoints(rep, res, label=None):
    if label:
        rep.line(f"{label}:")
    rep.line(f"{res['mode']}: {'periods':>10} {'wall':>10} {'events/s in segment':>20}   vs closed forms")
    prev_e, prev_w = 0, 0.0
    for c in res["checkpoints"] + [res["end"]]:
        seg = (c["events"] - prev_e) / (c["wall_s"] - prev_w) if c["wall_s"] > prev_w else float("nan")
        if "compare_failed" in c:
            vs = "not compared: " + c["compare_failed"]
        elif "equal" in c:
            vs = "all equal" if c["ok"] else "DIFFER: " + str(c["equal"])
        else:
            vs = "max rel err " + f"{max(c['rel_err'].values()):.1e}"
        rep.line(f"{'':6}{fmt_periods(c['events']):>10} {c['wall_s']:>9.2f}s {seg:>20,.0f}   {vs}")
        prev_e, prev_w = c["events"], c["wall_s"]


# --- 3b. long runs off the fast path ----------------------------------------------------------

def sec_long_general(rep, args, cfg):
    import thickflow_events as tfe
    gp, cp = cfg["general_periods"], cfg["cell_periods"]
    rep.section(f"3b. long runs off the fast path (float): {fmt_count(gp)} periods on the general path, "
                f"{fmt_count(cp)} periods of a closed cell")
    rep.line("each run in a fresh subprocess; the checks at powers of ten are not timed")
    rep.results["long-general"] = {}
    for name, runner in (("general", long_general_one), ("cell", long_cell_one)):
        guarded(rep, "3b", f"float {name} long run", runner, rep, args, cfg, tfe)


def probe_rate(rep, key, mode, sim_options):
    """Events/s of figure 7's ``key`` run if it was measured, else of a short probe."""
    rate = rep.results.get("ratios", {}).get(key, {}).get(mode, {}).get("rate")
    return rate if rate else measure_rate(mode, 500, 5_000, "step", sim_options)["rate"]


def plan_note(rep, label, measured, periods, estimate, args):
    if measured < periods:
        rep.line(f"{label}: the full run would take ~{fmt_s(estimate)} (> --budget {args.budget:.0f} s): "
                 f"measuring {measured:,} periods and EXTRAPOLATING (use --full for the real run)")


def long_general_one(rep, args, cfg, tfe):
    periods, label = cfg["general_periods"], "float general path"
    if not has_parameter(tfe.Simulation, "fast"):
        rep.note("3b", "Simulation has no 'fast' parameter: the default path is the only one")
        return
    rate = (rep.results.get("general_rate", {}).get("float", {}).get("rate")
            or probe_rate(rep, "general", "float", {"fast": False}))
    measured, estimate = plan_length(args, periods, cfg["general_extrapolate_from"], rate)
    plan_note(rep, label, measured, periods, estimate, args)
    res = run_worker("long-general", "float", measured, args.repo)
    rep.results["long-general"]["general"] = res
    print_checkpoints(rep, res, label)
    end = res["end"]
    if res["unsupported"]:
        rep.unsupported("3b", f"{label}, {measured:,} periods", res["unsupported"])
        if end and "rel_err" in end:
            errs = ", ".join(f"{k} {v:.1e}" for k, v in end["rel_err"].items())
            rep.note("3b", f"{label} at t_{end['n']:,}, the last event before it: relative errors {errs}", "INFO")
        return
    if res["ended_early"]:
        rep.check("3b", f"{label} goes on: the queue ran EMPTY after {res['events']:,} events", False)
    projected = res["wall_s"] * 2 * GENERAL_TARGET_PERIODS / res["events"]
    how = ("measured" if res["events"] == 2 * GENERAL_TARGET_PERIODS
           else f"EXTRAPOLATED linearly from {res['events']:,} events ({fmt_s(res['wall_s'])})")
    res["projected_s"], res["projected_how"] = projected, how
    rep.note("3b", f"{label} {fmt_count(GENERAL_TARGET_PERIODS)} periods: {fmt_s(projected)}, {how}; "
                   f"{fmt_rate(res['rate'])}", "INFO")
    errs = ", ".join(f"{k} {v:.1e}" for k, v in end["rel_err"].items())
    rep.target("3b", f"{label} at t_{end['n']:,}: relative errors {errs} against the closed forms "
                     f"(target <= 1e-9)", end["ok"])


def long_cell_one(rep, args, cfg, tfe):
    from workloads import CELL_PHASE, CELL_SAMPLES, CELL_WIDTH, cell_options
    periods, label = cfg["cell_periods"], f"float closed cell (ClosedWall(at=-{CELL_WIDTH}))"
    if not has_parameter(tfe.Simulation, "far") or not hasattr(tfe, "ClosedWall"):
        rep.note("3b", "no closed cell: Simulation has no 'far' parameter or tfe has no ClosedWall")
        return
    rate = probe_rate(rep, "cell", "float", cell_options())
    measured, estimate = plan_length(args, periods, cfg["cell_extrapolate_from"], rate)
    plan_note(rep, label, measured, periods, estimate, args)
    res = run_worker("cell", "float", measured, args.repo)
    rep.results["long-general"]["cell"] = res
    rep.line(f"{label}: one run_until per period P = {res['cell_period']}, stopping at (k + {CELL_PHASE}) P; "
             f"reference state at k = {res['reference_periods']}; the law r(t + nP) = r(t), "
             f"h(t + nP) = h(t) + n v r0 P / L at {CELL_SAMPLES} points of [-{CELL_WIDTH}, 0]")
    rep.line(f"{'':6}{'periods':>10} {'wall':>10} {'events/s in segment':>20}   max rel err r, h")
    prev_e, prev_w = 0, 0.0
    for c in res["checkpoints"] + ([res["end"]] if res["end"] else []):
        seg = (c["events"] - prev_e) / (c["wall_s"] - prev_w) if c["wall_s"] > prev_w else float("nan")
        rep.line(f"{'':6}{c['periods']:>10,} {c['wall_s']:>9.2f}s {seg:>20,.0f}   "
                 f"{c['rel_err']['r']:.1e}, {c['rel_err']['h']:.1e}")
        prev_e, prev_w = c["events"], c["wall_s"]
    if res["unsupported"]:
        rep.unsupported("3b", f"{label}, {measured:,} periods (done {res['done_periods']:,})", res["unsupported"])
        return
    projected = res["wall_s"] * CELL_TARGET_PERIODS / res["done_periods"]
    how = ("measured" if res["done_periods"] == CELL_TARGET_PERIODS
           else f"EXTRAPOLATED linearly from {res['done_periods']:,} periods ({fmt_s(res['wall_s'])})")
    res["projected_s"], res["projected_how"] = projected, how
    rep.note("3b", f"{label} {fmt_count(CELL_TARGET_PERIODS)} periods: {fmt_s(projected)}, {how}; "
                   f"finished {res['done_periods']:,} periods ({res['events']:,} events, {fmt_rate(res['rate'])})",
             "INFO")
    end = res["end"]
    if end:
        rep.target("3b", f"{label} after {end['periods'] - res['reference_periods']:,} periods: periodicity law, "
                         f"relative errors r {end['rel_err']['r']:.1e}, h {end['rel_err']['h']:.1e} (target <= 1e-9)",
                   end["ok"])


# --- 7. cost per event against the paper's problem ------------------------------------------------

def ratio_cases(cfg, tfe):
    """The runs of figure 7: ``(key, mode, label, warmup, events, sim_options)``, the reference first;
    and the notes on the runs the API cannot make."""
    from workloads import CELL_WIDTH, as_model_numbers, cell_options, terraces
    w = cfg["ratio_warmup"]
    n = {"exact": cfg["ratio_exact_events"], "float": cfg["ratio_float_events"]}
    cases, missing = [], []
    for mode in ("exact", "float"):
        cases.append(("paper", mode, "paper's problem, default path", w, n[mode], None))
    if has_parameter(tfe.Simulation, "fast"):
        for mode in ("exact", "float"):
            cases.append(("general", mode, "paper's problem, general path (fast=False)", w, n[mode], {"fast": False}))
    else:
        missing.append("general path: Simulation has no 'fast' parameter")
    if has_parameter(tfe.Simulation, "far") and hasattr(tfe, "ClosedWall"):
        for mode in ("exact", "float"):
            cases.append(("cell", mode, f"closed cell, far=ClosedWall(at=-{CELL_WIDTH})", w, n[mode], cell_options()))
    else:
        missing.append("closed cell: Simulation has no 'far' parameter or tfe has no ClosedWall")
    pile = as_model_numbers(terraces(cfg["ratio_terraces"]), "float")
    cases.append(("terraces", "float", f"pile of {cfg['ratio_terraces']} terraces ({len(pile)} points, foot at "
                                       f"x = {pile[0][0]:g}), from the start", 0, cfg["ratio_pile_events"],
                  {"pile": pile}))
    return cases, missing


def sec_ratios(rep, args, cfg):
    import thickflow_events as tfe
    repeats = cfg["repeats"]
    rep.section("7. cost per event: the general path, a closed cell and a pile of terraces against the "
                "paper's problem on the default path")
    cases, missing = ratio_cases(cfg, tfe)
    rep.line(f"microseconds per event of a sim.step() loop, best of {repeats} fresh runs; the runs are interleaved "
             f"(every case once, {repeats} times) after an untimed warm-up run of each case; each run skips its first "
             f"{cfg['ratio_warmup']:,} events, except the pile, timed from its first event (covering it is the workload)")
    for text in missing:
        rep.note("7", text)
    runs, stopped, crashed = {(k, m): [] for k, m, *_ in cases}, {}, {}

    def measure(key, mode, warmup, events, opts):
        """One run of a case; a crash is kept for the report, and the other cases go on."""
        try:
            return measure_rate(mode, warmup, events, "step", opts)
        except Exception as exc:
            traceback.print_exc()
            crashed[key, mode] = f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''}"
            return None

    for key, mode, _, _, events, opts in cases:                   # the warm-up
        measure(key, mode, 0, min(events, 2_000), opts)
    for _ in range(repeats):
        for key, mode, _, warmup, events, opts in cases:
            if (key, mode) in stopped or (key, mode) in crashed:  # neither goes away on a second run
                continue
            r = measure(key, mode, warmup, events, opts)
            if r is not None:
                runs[key, mode].append(r)
                if r["unsupported"]:
                    stopped[key, mode] = r["unsupported"]
    out = rep.results["ratios"] = {}
    for key, mode, label, warmup, events, _ in cases:
        text = f"{mode} {label}"
        rs = runs[key, mode]
        if (key, mode) in crashed:
            out.setdefault(key, {})[mode] = {"label": label, "crashed": crashed[key, mode]}
            rep.check("7", f"{text} crashed: {crashed[key, mode]}", False)
            continue
        best = max(rs, key=lambda r: r["rate"] if r["rate"] == r["rate"] else -1.0)
        us = [1e6 / r["rate"] for r in rs if r["rate"] == r["rate"]]
        fig = out.setdefault(key, {})[mode] = {
            "label": label, "warmup": warmup, "events": best["events"], "requested": events,
            "us_per_event": min(us) if us else None, "all_us_per_event": us, "rate": best["rate"],
            "unsupported": stopped.get((key, mode)), "front_end": best["front_end"], "ended_at": best["ended_at"]}
        if fig["unsupported"]:
            rep.unsupported("7", text, fig["unsupported"])
            continue
        if best["ended_at"] is not None:
            rep.check("7", f"{text} goes on: the queue ran EMPTY after {best['ended_at']:,} events", False)
        spread = ", ".join(f"{x:.2f}" for x in us)
        where = f" after {warmup:,}" if warmup else ""
        front = f"; front at x = {best['front_end']:.4g} at the end" if key == "terraces" and best["front_end"] is not None else ""
        figure = f"{text}: {fig['us_per_event']:.2f} us/event (runs: {spread}) over {best['events']:,} events{where}{front}"
        ref = out.get("paper", {}).get(mode, {})
        if key == "paper":
            rep.note("7", f"{figure} (the reference)", "INFO")
        elif not ref.get("us_per_event"):
            rep.note("7", f"{figure}; no {mode} reference to compare with")
        else:
            fig["ratio"] = ratio = fig["us_per_event"] / ref["us_per_event"]
            fig["target"] = target = RATIO_TARGETS[key, mode]
            rep.target("7", f"{figure}: x{ratio:.2f} the {mode} reference (target <= {target:g}x)", ratio <= target)


# --- 4. memory ---------------------------------------------------------------------------------

def sec_memory(rep, args, cfg):
    rep.section("4. memory: a short run against a long one, no history (Simulation(history=False))")
    rep.results["memory"] = {"rss": {}, "tracemalloc": {}}
    rep.line("peak RSS (VmHWM of /proc/self/status) of a fresh subprocess per run; 'none' = import and build only")
    rep.line("(not getrusage's ru_maxrss: on Linux it survives exec and starts at the parent's RSS at fork)")
    for mode in ("float", "exact"):
        try:
            memory_rss(rep, args, cfg, mode)
        except Exception as exc:
            traceback.print_exc()
            rep.check("4", f"{mode} peak RSS runs crashed: {type(exc).__name__}: {str(exc).splitlines()[-1]}", False)
    rep.line("Python heap (tracemalloc, in a fresh subprocess): peak over build + run, and what is left at the end")
    for mode in ("float", "exact"):
        try:
            memory_traced(rep, args, cfg, mode)
        except Exception as exc:
            traceback.print_exc()
            rep.check("4", f"{mode} tracemalloc runs crashed: {type(exc).__name__}: {str(exc).splitlines()[-1]}", False)


def ended_note(res):
    return f" [queue ran EMPTY at event {res['events']:,}]" if res.get("ended_early") else ""


def memory_rss(rep, args, cfg, mode):
    small = min(cfg["mem_small"], max(1, cfg["periods"] // 10))
    big = rep.results.get("long", {}).get(mode)           # the long run of figure 3, if it ran
    if big is None:
        measured, _ = plan_long(rep, args, cfg, mode)
        big = run_worker("long", mode, measured, args.repo)
    base = run_worker("long", mode, 0, args.repo)
    short = run_worker("long", mode, small, args.repo)
    ratio = big["peak_rss_mb"] / short["peak_rss_mb"]
    rep.results["memory"]["rss"][mode] = {
        "none_mb": base["peak_rss_mb"], "short_events": short["events"], "short_mb": short["peak_rss_mb"],
        "long_events": big["events"], "long_mb": big["peak_rss_mb"], "ratio": ratio,
        "ru_maxrss_mb": {"none": base["ru_maxrss_mb"], "short": short["ru_maxrss_mb"], "long": big["ru_maxrss_mb"]}}
    rep.target("4", f"{mode} peak RSS: none {base['peak_rss_mb']:.1f} MB, {fmt_periods(short['events'])} periods "
                    f"{short['peak_rss_mb']:.1f} MB{ended_note(short)}, {fmt_periods(big['events'])} periods "
                    f"{big['peak_rss_mb']:.1f} MB{ended_note(big)}, ratio {ratio:.3f} (target <= {MEMORY_GROWTH_LIMIT})",
               ratio <= MEMORY_GROWTH_LIMIT)


def memory_traced(rep, args, cfg, mode):
    a, b = (run_worker("trace", mode, p, args.repo) for p in cfg[f"trace_{mode}"])
    ratio = b["peak_kb"] / a["peak_kb"]
    rep.results["memory"]["tracemalloc"][mode] = {"short": a, "long": b, "ratio": ratio}
    ok = ratio <= MEMORY_GROWTH_LIMIT or b["peak_kb"] - a["peak_kb"] <= MEMORY_SLACK_KB
    rep.target("4", f"{mode} tracemalloc peak: {fmt_periods(a['events'])} periods {a['peak_kb']:.0f} KiB "
                    f"(end {a['current_kb']:.0f}){ended_note(a)}, {fmt_periods(b['events'])} periods "
                    f"{b['peak_kb']:.0f} KiB (end {b['current_kb']:.0f}){ended_note(b)}, ratio {ratio:.3f} "
                    f"(target <= {MEMORY_GROWTH_LIMIT} or within {MEMORY_SLACK_KB} KiB)", ok)


# --- 5. gmpy2 ------------------------------------------------------------------------------------

def gmpy2_status():
    """(available, reason): gmpy2 importable and ThickFlow taking a ``backend`` parameter."""
    import thickflow_events as tfe
    reasons = []
    if importlib.util.find_spec("gmpy2") is None:
        reasons.append("gmpy2 is not importable")
    if not has_parameter(tfe.ThickFlow, "backend"):
        reasons.append(f"ThickFlow has no 'backend' parameter (signature {inspect.signature(tfe.ThickFlow)})")
    return not reasons, "; ".join(reasons)


def compare_backends(n, warmup):
    """Rates of the exact run with Fractions and with gmpy2, and whether the event times are identical."""
    from workloads import as_fraction, paper_problem
    runs = {}
    for mode in ("exact", "gmpy2"):
        sim, _ = paper_problem(mode)
        sim.run_events(warmup)
        t0 = time.perf_counter()
        evs = sim.run_events(n)
        runs[mode] = {"rate": n / (time.perf_counter() - t0), "times": [ev.time for ev in evs],
                      "type": type(evs[-1].time).__name__}
    a, b = runs["exact"]["times"], runs["gmpy2"]["times"]
    identical = len(a) == len(b) == n and all(as_fraction(x) == as_fraction(y) for x, y in zip(a, b))
    return {"fractions_rate": runs["exact"]["rate"], "backend_rate": runs["gmpy2"]["rate"],
            "speedup": runs["gmpy2"]["rate"] / runs["exact"]["rate"], "identical_times": identical,
            "backend_time_type": runs["gmpy2"]["type"], "events": n}


def sec_gmpy2(rep, args, cfg):
    rep.section("5. optional gmpy2 backend: ThickFlow(..., backend=\"gmpy2\")")
    ok, reason = gmpy2_status()
    if not ok:
        rep.results["gmpy2"] = {"available": False, "reason": reason}
        rep.note("5", f"gmpy2 backend not available: {reason}")
        return
    r = compare_backends(cfg["gmpy2_events"], cfg["exact_warmup"])
    rep.results["gmpy2"] = {"available": True, **r}
    rep.line(f"{r['events']:,} exact events after {cfg['exact_warmup']:,}, run_events: fractions "
             f"{fmt_rate(r['fractions_rate'])}, gmpy2 {fmt_rate(r['backend_rate'])} (times are {r['backend_time_type']})")
    rep.note("5", f"gmpy2 speed-up on events/s: x{r['speedup']:.2f}", "INFO")
    rep.check("5", f"gmpy2 event times identical rationals to the fractions run ({r['events']:,} events)",
              r["identical_times"])
    # the long run of figure 3 with gmpy2
    rep.results["gmpy2"]["rate"] = r["backend_rate"]
    measured, estimate = plan_long(rep, args, cfg, "gmpy2")
    res = run_worker("long", "gmpy2", measured, args.repo)
    rep.results["gmpy2"]["long"] = res
    print_checkpoints(rep, res)
    projected = res["wall_s"] * TARGET_PERIODS * 2 / res["events"]
    how = "measured" if res["events"] == 2 * TARGET_PERIODS else f"EXTRAPOLATED linearly from {res['events']:,} events"
    frac = rep.results.get("long", {}).get("exact")
    vs = (f"; fractions took {fmt_s(frac['projected_1e6_s'])}: x{frac['projected_1e6_s'] / projected:.2f}"
          if frac and "projected_1e6_s" in frac else "")
    rep.target("5", f"gmpy2 10^6 periods: {fmt_s(projected)}, {how}{vs} (exact target <= "
                    f"{TARGETS['exact_long_s']:.0f} s)", projected <= TARGETS["exact_long_s"])
    end = res["end"]
    eq = ", ".join(f"{k} {'==' if v else '!='}" for k, v in end["equal"].items())
    rep.check("5", f"gmpy2 at t_{end['n']:,} = {end['time']}: {eq} closed forms", end["ok"])


# --- 6. against the grid solver --------------------------------------------------------------

def sec_grid(rep, args, cfg):
    import grid_compare as gc
    rep.section(f"6. against the grid solver (tests/grid_solver.py): h at t_10 within {gc.TOL:g}")
    g = gc.grid_search(cap=cfg["grid_cap"], budget_s=cfg["grid_budget"])
    eng = gc.engine_to_t10()
    rep.results["grid"] = {"grid": g, "engine": eng}
    rep.line(f"t_10 = {g['t']}, front x_f = {g['front']} = {float(Fraction(g['front'])):.4f}; grid domain "
             f"[-{g['L']:.2f}, 0], cfl 0.9, float64; errors against the closed form of h (absolute; h(0) = 6.5)")
    rep.line("norms: max = max over cells |h - h_exact|; L1/L = dx * sum |h - h_exact| / |x_f| (mean over the pile)")
    rep.line(f"{'n_cells':>8} {'dx':>9} {'seconds':>9} {'max err':>9} {'L1/L err':>9}")
    for row in g["rows"]:
        rep.line(f"{row['n_cells']:>8,} {row['dx']:>9.5f} {row['seconds']:>9.3f} {row['max']:>9.2e} {row['L1/L']:>9.2e}")
    rep.line(f"search: {fmt_s(g['search_seconds'])} in all (cap {g['cap']:,} cells, {g['budget_s']:.0f} s)")
    rep.line(f"engine (exact): build + run_until(t_10) + exact h profile + h at its {eng['n_values']} breaks: "
             f"{eng['seconds'] * 1e3:.2f} ms (best of 5); error exactly {eng['max_err']} "
             f"(h == closed form at {eng['n_probe']} points: every break of both, the midpoints, one left of x_f)")
    rep.results["grid"]["ratios"] = {}
    for norm, first in g["first"].items():
        if first is None:
            rep.note("6", f"grid never within {gc.TOL:g} in the {norm} norm up to {g['rows'][-1]['n_cells']:,} cells "
                          f"(last error {g['rows'][-1][norm]:.2e})", "INFO")
            continue
        cells = gc.engine_on_cells(first["n_cells"], g["L"])
        ratio = first["seconds"] / eng["seconds"]
        rep.results["grid"]["ratios"][norm] = {"n_cells": first["n_cells"], "grid_s": first["seconds"],
                                               "engine_s": eng["seconds"], "ratio": ratio,
                                               "engine_on_cells_s": cells["seconds"]}
        rep.note("6", f"{norm} norm: grid {first['n_cells']:,} cells, {fmt_s(first['seconds'])}, error "
                      f"{first[norm]:.2e}; engine {eng['seconds'] * 1e3:.2f} ms, error 0; grid/engine time "
                      f"x{ratio:,.0f} (engine with exact h at the same {first['n_cells']:,} cell centres: "
                      f"{cells['seconds'] * 1e3:.1f} ms, x{first['seconds'] / cells['seconds']:,.1f})", "INFO")


# --- profile -------------------------------------------------------------------------------------

def short_name(path, line, func):
    """``func (file:line)`` with the checkout's and the standard library's prefixes cut."""
    from workloads import REPO
    for prefix, label in ((os.path.join(REPO, ""), ""), (os.path.dirname(os.__file__) + os.sep, "<stdlib>/")):
        if path.startswith(prefix):
            path = label + path[len(prefix):]
    return func if path == "~" else f"{func} ({path}:{line})"


def profile_mode(mode, n, warmup=1_000, top=10, sim_options=None):
    """cProfile of ``sim.run_events(n)`` after a warm-up: the top functions by own and by cumulative time."""
    from workloads import paper_problem
    sim, _ = paper_problem(mode, sim_options)
    sim.run_events(warmup)
    prof = cProfile.Profile()
    prof.enable()
    sim.run_events(n)
    prof.disable()
    stats = pstats.Stats(prof).stats       # {(file, line, func): (cc, nc, tt, ct, callers)}
    total = sum(v[2] for v in stats.values())
    rows = [{"function": short_name(*k), "ncalls": v[1], "tottime": v[2], "cumtime": v[3]}
            for k, v in stats.items()]
    fractions = sum(v[2] for k, v in stats.items() if k[0].endswith("fractions.py"))
    return {"mode": mode, "events": n, "total_s": total, "fractions_share": fractions / total,
            "by_tottime": sorted(rows, key=lambda r: -r["tottime"])[:top],
            "by_cumtime": sorted(rows, key=lambda r: -r["cumtime"])[:top]}


def sec_profile(rep, args, cfg):
    import thickflow_events as tfe
    rep.section(f"profile: cProfile of {cfg['profile_events']:,} events (after 1,000), top 10")
    rep.results["profile"] = {}
    runs = [("exact", None), ("float", None)]
    if has_parameter(tfe.Simulation, "fast"):
        runs += [("exact", {"fast": False}), ("float", {"fast": False})]
    for mode, opts in runs:
        name = mode if opts is None else f"{mode}, general path (fast=False)"
        p = profile_mode(mode, cfg["profile_events"], sim_options=opts)
        rep.results["profile"][name] = p
        rep.line(f"{name}: {fmt_s(p['total_s'])} under the profiler; "
                 f"own time in fractions.py: {100 * p['fractions_share']:.0f}%")
        for key, label in (("by_tottime", "own time"), ("by_cumtime", "cumulative time")):
            rep.line(f"  top 10 by {label}:")
            rep.line(f"    {'ncalls':>9} {'tottime':>8} {'cumtime':>8}  function")
            for r in p[key]:
                rep.line(f"    {r['ncalls']:>9,} {r['tottime']:>8.3f} {r['cumtime']:>8.3f}  {r['function']}")


# --- main ------------------------------------------------------------------------------------------

# --- 8. the command line -------------------------------------------------------------------------

CLI_TARGET = 1.5        # the command line's CPU against a plain step() loop's, both whole processes

_LOOP = ("import sys, thickflow_events as tfe\n"
         "sim = tfe.Simulation(tfe.ThickFlow(0.3, 1.0, 0.5), r0=1.0)\n"
         "step = sim.step\n"
         "for _ in range(int(sys.argv[1])):\n"
         "    step()\n")


def _child_cpu(argv, repo, cwd):
    """CPU seconds (user + system) of one fresh process running ``argv``, and its completed process."""
    import resource
    env = dict(os.environ, PYTHONPATH=repo + os.pathsep + os.environ.get("PYTHONPATH", ""))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run(argv, capture_output=True, text=True, env=env, cwd=cwd)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), proc


def sec_cli(rep, args, cfg):
    import tempfile
    n = cfg["cli_events"]
    repeats = cfg["repeats"]
    rep.section(f"8. the command line: {n:,} float events to csv against a step() loop (CPU of whole processes)")
    out = rep.results["cli"] = {"events": n}
    writer = "orjson (the extra 'fast')" if importlib.util.find_spec("orjson") else "repr (no orjson: the extra 'fast' is not installed)"
    out["writer"] = writer
    rep.line(f"the rows are written by {writer}")
    with tempfile.TemporaryDirectory() as tmp:
        csv_path = os.path.join(tmp, "f.csv")
        loop = [sys.executable, "-c", _LOOP, str(n)]
        run = [sys.executable, "-m", "thickflow_events", "run", "--float", "--events", str(n), "--format", "csv",
               "-o", csv_path]
        loops, clis = [], []
        for _ in range(repeats):
            cpu, proc = _child_cpu(loop, args.repo, tmp)
            if proc.returncode != 0:
                rep.check("8", f"the step() loop exited {proc.returncode}: {proc.stderr.strip()[:200]}", False)
                return
            loops.append(cpu)
            cpu, proc = _child_cpu(run, args.repo, tmp)
            if proc.returncode != 0:
                rep.check("8", f"thickflow run exited {proc.returncode}: {proc.stderr.strip()[:200]}", False)
                return
            clis.append(cpu)
        with open(csv_path) as fh:
            rows = sum(1 for _ in fh) - 1
        rep.check("8", f"the csv holds every event ({rows:,} rows for {n:,} events)", rows == n)
        helps = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            _child_cpu([sys.executable, "-m", "thickflow_events", "--help"], args.repo, tmp)
            helps.append(time.perf_counter() - t0)
    out.update({"loop_cpu_s": min(loops), "cli_cpu_s": min(clis), "all_loop": loops, "all_cli": clis,
                "help_wall_s": min(helps)})
    ratio = out["ratio"] = min(clis) / min(loops)
    rep.line(f"step() loop: {min(loops):.2f} s CPU (runs: {', '.join(f'{x:.2f}' for x in loops)})")
    rep.line(f"thickflow run --format csv -o: {min(clis):.2f} s CPU (runs: {', '.join(f'{x:.2f}' for x in clis)})")
    rep.target("8", f"the command line takes x{ratio:.2f} the loop's CPU (target <= {CLI_TARGET:g}x)",
               ratio <= CLI_TARGET)
    rep.note("8", f"thickflow --help: {min(helps) * 1000:.0f} ms wall", "INFO")


RUNNERS = {
    "float": lambda rep, args, cfg: sec_rate(rep, args, cfg, "float"),
    "exact": lambda rep, args, cfg: sec_rate(rep, args, cfg, "exact"),
    "general": sec_general, "ratios": sec_ratios, "long": sec_long, "long-general": sec_long_general,
    "memory": sec_memory, "gmpy2": sec_gmpy2, "grid": sec_grid, "profile": sec_profile, "cli": sec_cli,
}


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="small sizes: a smoke run in seconds")
    ap.add_argument("--only", metavar="NAME[,NAME]", help=f"run only these sections: {', '.join(SECTIONS)}")
    ap.add_argument("--periods", type=int, metavar="N",
                    help="length of the long runs, in periods: the long run (default 10^6) and both runs of "
                         "long-general (default 10^7 on the general path, 10^6 for the closed cell)")
    ap.add_argument("--full", action="store_true",
                    help="always run the long run in full, however long it takes (no extrapolation)")
    ap.add_argument("--budget", type=float, default=600.0, metavar="SECONDS",
                    help="run a long run in full when its estimated time is within this (default 600 s); "
                         "otherwise measure 10^5 periods and extrapolate")
    ap.add_argument("--repo", default=os.path.dirname(HERE),
                    help="the checkout to benchmark (default: the one holding this file)")
    ap.add_argument("--json", metavar="FILE", help="also write every figure to FILE as JSON")
    args = ap.parse_args(argv)
    args.repo = os.path.abspath(args.repo)
    names = SECTIONS if not args.only else [n.strip() for n in args.only.split(",") if n.strip()]
    unknown = [n for n in names if n not in SECTIONS]
    if unknown:
        ap.error(f"unknown section(s) {', '.join(unknown)}; choose from {', '.join(SECTIONS)}")
    if args.periods is not None and args.periods < 1:
        ap.error(f"--periods must be >= 1 (got {args.periods})")
    args.names = names
    return args


def main(argv=None):
    args = parse_args(sys.argv[1:] if argv is None else argv)
    os.environ["THICKFLOW_BENCH_REPO"] = args.repo
    import workloads  # noqa: F401  (puts args.repo first on sys.path)
    cfg = {k: v[1 if args.quick else 0] for k, v in SIZES.items()}
    if args.periods is not None:
        cfg["periods"] = cfg["general_periods"] = cfg["cell_periods"] = args.periods
    rep = Report()
    t0 = time.perf_counter()
    sec_machine(rep, args, cfg)
    prev = rep.results["machine"]["fingerprint"]
    for name in args.names:
        try:
            RUNNERS[name](rep, args, cfg)
        except Exception as exc:               # report and go on with the other sections
            traceback.print_exc()
            rep.failures.append(f"{name}: crashed: {exc!r}")
            rep.verdicts.append((name, f"crashed: {type(exc).__name__}: {exc}".splitlines()[0], "FAIL"))
        now = package_fingerprint(args.repo)
        if now["sources_sha256"] != prev["sources_sha256"]:     # others edit the package concurrently
            a, b = prev["blobs"], now["blobs"]
            changed = ", ".join(sorted(f for f in a.keys() | b.keys() if a.get(f) != b.get(f)))
            text = f"the package sources CHANGED during this section ({changed})"
            rep.verdicts.append((name, f"{text}: its figures may mix two versions; run it again", "WARN"))
            rep.line(f"WARNING: {text}")
            prev = now
    rep.summary()
    rep.line(f"total wall time {fmt_s(time.perf_counter() - t0)}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rep.results, f, indent=1, default=str)
    return 1 if rep.failures else 0


if __name__ == "__main__":
    sys.exit(main())
