"""Instructions per event, counted by valgrind's callgrind: figures that do not depend on the load
of the machine, for comparing two checkouts on a busy or throttled one.

    python benchmarks/icount.py                          # this checkout
    python benchmarks/icount.py --repo /path/a --repo /path/b
    python benchmarks/icount.py --only cell-float,terraces-float
    python benchmarks/icount.py --repeat 3 --only cell-exact          # the fewest of three runs

Each case is run twice in a fresh ``python`` under ``valgrind --tool=callgrind``, for a short and
a long number of ``sim.step()`` calls; the difference of the two instruction counts over the
difference of the event counts is the cost of one event, start-up and imports cancelled out.
With ``--repeat N`` each run is done N times and the fewest instructions are kept: a run now and
then counts millions more (10 M in one of three runs of 2,200 events of the fast path), which
would otherwise move the cost of one event by a few percent. The
cases are those of ``run.py --only ratios`` (the paper's problem on the fast and the general
path, a closed cell at x = -2, a pile of 100 terraces), exact (Fractions) and float. The ratio to
the fast path of the same number type is printed too. Needs valgrind (Debian's ``valgrind``).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

#: case -> (short, long) numbers of events
CASES = {
    "fast-float": (1000, 21000),
    "fast-exact": (200, 2200),
    "general-float": (200, 2200),
    "general-exact": (100, 600),
    "cell-float": (200, 2200),
    "cell-exact": (100, 600),
    "terraces-float": (100, 1100),
}

_CHILD = r"""
import sys
repo, case, n = sys.argv[1], sys.argv[2], int(sys.argv[3])
sys.path.insert(0, repo)
sys.path.insert(0, sys.argv[4])
import thickflow_events as tfe
import workloads
assert tfe.__file__.startswith(repo), tfe.__file__
kind, mode = case.rsplit("-", 1)
options = {"fast": False} if kind == "general" else workloads.cell_options() if kind == "cell" else {}
if kind == "terraces":
    options = {"pile": workloads.as_model_numbers(workloads.terraces(100), mode)}
sim, _ = workloads.paper_problem(mode, options)
for _ in range(n):
    sim.step()
"""


def instructions(repo: str, case: str, n: int) -> int:
    """Instructions callgrind collects for ``n`` events of ``case`` in a fresh process."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        proc = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", sys.executable,
                               "-c", _CHILD, repo, case, str(n), HERE], capture_output=True, text=True)
        found = re.search(r"Collected : (\d+)", proc.stderr)
        if proc.returncode != 0 or found is None:
            raise SystemExit(f"{case} ({repo}) failed:\n{proc.stderr[-2000:]}")
        return int(found.group(1))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repo", action="append", help="checkout to measure (repeatable; default: this one)")
    ap.add_argument("--only", help="comma-separated cases: " + ", ".join(CASES))
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs of each count; the fewest instructions are kept (default 1)")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        print(f"--repeat: {args.repeat} is not a number of runs; give 1 or more", file=sys.stderr)
        return 2
    if shutil.which("valgrind") is None:
        print("valgrind is not installed (Debian: apt install valgrind)", file=sys.stderr)
        return 2
    repos = [os.path.abspath(r) for r in (args.repo or [ROOT])]
    cases = list(CASES) if not args.only else [c.strip() for c in args.only.split(",")]
    unknown = [c for c in cases if c not in CASES]
    if unknown:
        print(f"--only: unknown case(s) {', '.join(unknown)}; choose from {', '.join(CASES)}", file=sys.stderr)
        return 2
    for ref in ("fast-float", "fast-exact"):            # the ratios need the fast path of each type
        if any(c.endswith(ref.split("-")[1]) for c in cases) and ref not in cases:
            cases.insert(0, ref)
    for repo in repos:
        print(f"== {repo}")
        per = {}
        for case in cases:
            short, long = CASES[case]
            low = min(instructions(repo, case, long) for _ in range(args.repeat))
            per[case] = (low - min(instructions(repo, case, short) for _ in range(args.repeat))) / (long - short)
            ref = per.get("fast-" + case.rsplit("-", 1)[1])
            ratio = f"  x{per[case] / ref:.2f} the fast path" if ref else ""
            print(f"  {case:16s} {per[case] / 1e3:9.1f} k instructions/event{ratio}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
