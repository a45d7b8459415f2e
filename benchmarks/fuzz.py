"""Fuzz run of thickflow_events: ``python benchmarks/fuzz.py --count N --seed S [--repo PATH]``.

Each seed S, S+1, ..., S+N-1 gives one valid scenario (``tests/fuzzgen.py``: terraces, critical
and near-critical piles, zigzags, cliffs, long inflow schedules, far boundaries, v/v_u from 1e-3
to 1e3, theta_f from 1e-3 to 100), played through the public API only: exact up to its horizon or
400 events, then as floats up to the time the exact run reached. The report counts per mode

  ok           the run reached its horizon or the event cap
  unsupported  UnsupportedRegimeError
  hang         no progress: more than 200 events at one time
  slow         the wall-clock budget per run (``--budget``, SIGALRM) ran out while the run was
               still making progress (events at distinct times)
  internal     any other exception (its type, place and message are kept)

and for the pair

  float refuses what exact runs   the exact run is ok, the float run is not
  float profile mismatch          relative L1 distance of r or of h > 1e-9 at the exact run's
                                  final time (computed exactly, in rationals, from the
                                  breakpoints of the PiecewiseLinear profiles; r's relative
                                  to the size of its terms, r + k h)
  mass balance broken             exact: mass() + outflow() - mass(t=0) != inflow_mass()

with up to 5 reproducer seeds per failing category (``--seeds 12,57`` replays chosen seeds and
prints each one's outcome). ``--repo PATH`` imports thickflow_events from another checkout, so the
same scenarios measure two versions. The exit status is 0 whatever the engine does; only a crash of
this script gives another.

    python benchmarks/fuzz.py --count 3000 --seed 1
    python benchmarks/fuzz.py --repo /path/to/other/checkout --count 500 --seed 1 --json out.json
    python benchmarks/fuzz.py --seeds 17,18
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from collections import Counter

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

MODES = ("exact", "float")
STATUSES = ("ok", "unsupported", "hang", "slow", "internal")
FAILING = ("hang", "slow", "internal")
SHOWN = 5


def parse(argv):
    """The command line."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--count", type=int, default=200, help="number of seeds (default 200)")
    ap.add_argument("--seed", type=int, default=1, help="first seed (default 1)")
    ap.add_argument("--seeds", default=None, help="comma-separated seeds to replay instead")
    ap.add_argument("--repo", default=ROOT, help="checkout to import thickflow_events from")
    ap.add_argument("--json", default=None, help="also write every result and the counts here")
    ap.add_argument("--events", type=int, default=None, help="event cap per exact run (default 400)")
    ap.add_argument("--budget", type=float, default=20.0,
                    help="wall-clock seconds per run before it counts as slow (default 20)")
    ap.add_argument("--max-seconds", type=float, default=None,
                    help="stop starting new seeds after this many seconds, and report what ran")
    return ap.parse_args(argv)


def load(repo):
    """Import thickflow_events from ``repo`` and the scenario generator from this checkout."""
    sys.path.insert(0, os.path.join(ROOT, "tests"))
    sys.path.insert(0, repo)
    import thickflow_events as tfe
    import fuzzgen
    return tfe, fuzzgen


def share(n, total):
    return f"{100.0 * n / total:5.1f}%" if total else "   - "


def report(results, counts, fuzzgen, header, out=sys.stdout):
    """Print the outcome table, the pair checks and the reproducers."""
    total = len(results)
    p = lambda *a: print(*a, file=out)  # noqa: E731
    for line in header:
        p(line)
    p("")
    p(f"{'outcome':<14}" + "".join(f"{m:>20}" for m in MODES))
    for st in STATUSES:
        cells = "".join(f"{counts[m].get(st, 0):>12} {share(counts[m].get(st, 0), total)}" for m in MODES)
        p(f"{st:<14}{cells}")
    p(f"{'total':<14}" + "".join(f"{total:>12} {share(total, total)}" for _ in MODES))
    p("")
    exact_ok = counts["exact"].get("ok", 0)
    p(f"{'pair check':<34}{'count':>8}{'of all':>9}{'of exact ok':>13}")
    for key, name in fuzzgen.CATEGORIES.items():
        n = counts["pair"][key]
        p(f"{name:<34}{n:>8}{share(n, total):>9}{share(n, exact_ok):>13}")
    info = sum(1 for r in results if r["exact"]["status"] == "unsupported" and r["float"]["status"] == "ok")
    p(f"{'(float runs what exact refuses)':<34}{info:>8}{share(info, total):>9}")

    def seeds_line(res, msg):
        return f"  seed {res['seed']:>7}  [{res['label']}]\n           {msg}"

    p("")
    p("reproducers (python benchmarks/fuzz.py --seeds N)")
    any_failure = False
    for mode in MODES:
        for st in FAILING:
            bad = [r for r in results if r[mode]["status"] == st]
            if bad:
                any_failure = True
                p(f"- {mode} {st}: {len(bad)}")
                for r in bad[:SHOWN]:
                    p(seeds_line(r, r[mode]["message"]))
    for key, name in fuzzgen.CATEGORIES.items():
        bad = [r for r in results if key in r["failures"]]
        if bad:
            any_failure = True
            p(f"- {name}: {len(bad)}")
            for r in bad[:SHOWN]:
                p(seeds_line(r, r["failures"][key]))
    if not any_failure:
        p("  (none)")

    p("")
    p("breakdown (exact mode; first words of the message)")
    for st in ("internal", "unsupported", "hang", "slow"):
        c = Counter(_gist(r["exact"]["message"]) for r in results if r["exact"]["status"] == st)
        for gist, n in c.most_common(6):
            p(f"  {st:<12}{n:>6}  {gist}")
    c = Counter(_gist(r["failures"]["float_refuses"])
                for r in results if "float_refuses" in r["failures"])
    for gist, n in c.most_common(6):
        p(f"  {'float-refuses':<12}{n:>6}  {gist}")


def _gist(msg):
    """The stable head of a message: cut before the first time, place or number."""
    for cut in (" at t = ", " t = ", " after ", ": speed", "; ", " (got"):
        i = msg.find(cut)
        if i > 20:
            msg = msg[:i]
    return msg[:110]


def main(argv=None):
    args = parse(argv)
    repo = os.path.abspath(args.repo)
    tfe, fuzzgen = load(repo)
    where = os.path.dirname(os.path.abspath(tfe.__file__))
    if not where.startswith(repo):
        print(f"warning: thickflow_events came from {where}, not from {repo}", file=sys.stderr)
    if args.seeds:
        seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    else:
        seeds = list(range(args.seed, args.seed + args.count))
    cap = args.events or fuzzgen.EVENT_CAP
    started = time.perf_counter()
    results = []
    stopped = None
    for i, seed in enumerate(seeds):
        if args.max_seconds is not None and time.perf_counter() - started > args.max_seconds:
            stopped = i
            break
        res = fuzzgen.run_pair(tfe, seed, event_cap=cap, budget=args.budget)
        results.append(res)
        if args.seeds:
            e, f = res["exact"], res["float"]
            print(f"seed {seed} [{res['label']}]\n  exact: {e['status']} after {e['events']} events, "
                  f"t = {e['time']} {e['message']}\n  float: {f['status']} after {f['events']} "
                  f"events, t = {f['time']} {f['message']}\n  rel L1 r {res['rel_r']}, h {res['rel_h']}; "
                  f"failures: {res['failures'] or 'none'}")
        elif (i + 1) % 100 == 0:
            c = fuzzgen.tally(results)
            print(f"[{i + 1}/{len(seeds)} in {time.perf_counter() - started:.0f} s] exact {c['exact']} "
                  f"float {c['float']} pair {c['pair']}", file=sys.stderr, flush=True)
    elapsed = time.perf_counter() - started
    counts = fuzzgen.tally(results)
    first, last = (results[0]["seed"], results[-1]["seed"]) if results else (None, None)
    header = [
        "thickflow_events fuzz run",
        f"package      {where}",
        f"seeds        {len(results)} run"
        + (f" ({first}..{last})" if not args.seeds else f" ({','.join(map(str, seeds))})")
        + (f", stopped by --max-seconds before seed {seeds[stopped]}" if stopped is not None else ""),
        f"limits       {cap} events per exact run, {fuzzgen.SAME_TIME_CAP} events at one time, "
        f"{args.budget:g} s per run; float tolerance {fuzzgen.TOLERANCE:g} relative L1 (exact, from breakpoints)",
        f"wall clock   {elapsed:.0f} s on {platform.machine()} {platform.python_version()}, "
        f"{os.cpu_count()} cores",
    ]
    report(results, counts, fuzzgen, header)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"header": header, "counts": counts, "results": results}, fh, indent=1, default=str)
    return 0


if __name__ == "__main__":
    sys.exit(main())
