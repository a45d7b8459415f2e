"""Mutation score of the physics: how many mutants of a module the fast subset of the tests kills.

    pip install cosmic-ray
    python benchmarks/mutation.py                          # laws.py, the fast subset
    python benchmarks/mutation.py --module thickflow_events/boundaries.py --module thickflow_events/zone.py
    python benchmarks/mutation.py --sample 5               # every 5th mutant: a quick, deterministic score
    python benchmarks/mutation.py --report-only --keep DIR # the report of a kept session again
    python benchmarks/mutation.py --recheck --keep DIR     # its survivors against the tests as they are now

Each module is mutated by cosmic-ray in a copy of the repository (the work tree is never touched),
and every mutant is run against ``FAST_TESTS`` with the Hypothesis profile ``mutation`` (derandomized, 8
examples), so a mutant is killed or not the same way on every run. Mutants that swap an arithmetic operator
for a bitwise or shift operator fail on any rational at once (TypeError), so they are left out by
default (``--all-operators`` runs them too). The report gives the score and every surviving
mutant (file, line, operator, and the mutated line), and is written to
``benchmarks/mutation-<module>.txt``.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile

HERE = pathlib.Path(__file__).resolve().parent
REPO = HERE.parent

#: The fast subset: the tests that run the laws directly or through short exact runs.
FAST_TESTS = [
    "tests/test_laws.py",
    "tests/test_engine_paper.py",
    "tests/test_scenarios.py",
    "tests/test_far.py",
    "tests/test_engine_loop.py",
    "tests/test_fastpath.py",
    "tests/test_invariants.py",
    "tests/test_check_invariants.py",
    "tests/test_laws_pde.py",
    "tests/test_cliffs.py",
]

#: Operators whose mutants raise TypeError on any Fraction: not worth a test run each.
TRIVIAL = ("BitOr", "BitAnd", "BitXor", "LShift", "RShift")


def config(module, tests, timeout):
    cmd = " ".join([sys.executable, "-m", "pytest", "-x", "-q", "-n", "0", "-p", "no:cacheprovider", *tests])
    return (f'[cosmic-ray]\nmodule-path = "{module}"\ntimeout = {timeout}\nexcluded-modules = []\n'
            f'test-command = "{cmd}"\n\n[cosmic-ray.distributor]\nname = "local"\n')


def copy_repo(dest):
    files = subprocess.run(["git", "ls-files"], cwd=REPO, capture_output=True, text=True, check=True).stdout.split()
    for f in files:
        src = REPO / f
        if src.is_file():
            target = dest / f
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, target)


def skip_trivial(session):
    """Mark the mutants of TRIVIAL operators as skipped (left out), so exec does not run them."""
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult
    with use_db(str(session)) as db:
        jobs = [item.job_id for item in db.work_items
                if any(m.operator_name.endswith(f"_{t}") for m in item.mutations for t in TRIVIAL)]
        db.set_multiple_results(jobs, WorkResult(output="left out: TypeError on any rational",
                                                 worker_outcome=WorkerOutcome.SKIPPED))
    return len(jobs)


def keep_sample(session, every):
    """Keep every ``every``-th mutant still to run (in the order of the module's source) and mark
    the others skipped: a deterministic sample, for a quick score."""
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import WorkerOutcome, WorkResult
    with use_db(str(session)) as db:
        pending = sorted(db.pending_work_items,
                         key=lambda item: (item.mutations[0].start_pos, item.mutations[0].operator_name))
        out = [item.job_id for i, item in enumerate(pending) if i % every]
        db.set_multiple_results(out, WorkResult(output=f"not in the sample (1 in {every})",
                                                worker_outcome=WorkerOutcome.SKIPPED))
    return len(pending) - len(out)


def recheck(session, module, work, env):
    """Run every surviving mutant again against the tests as they are now in the repository (the
    copy's tests are refreshed first); a mutant the new tests kill is recorded as killed."""
    from cosmic_ray.work_db import use_db
    from cosmic_ray.work_item import TestOutcome, WorkerOutcome, WorkResult
    for f in subprocess.run(["git", "ls-files", "tests"], cwd=REPO, capture_output=True, text=True,
                            check=True).stdout.split():
        shutil.copy2(REPO / f, work / f)
    original = (work / module).read_text()
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-n", "0", "-p", "no:cacheprovider", *FAST_TESTS]
    with use_db(str(session)) as db:
        survivors = [(item, result) for item, result in db.completed_work_items
                     if result.test_outcome == TestOutcome.SURVIVED]
        killed = 0
        for item, result in survivors:
            m = item.mutations[0]
            try:
                subprocess.run(["cosmic-ray", "apply", module, m.operator_name, str(m.occurrence)],
                               cwd=work, env=env, check=True, capture_output=True)
                proc = subprocess.run(cmd, cwd=work, env=env, capture_output=True, text=True)
            finally:
                (work / module).write_text(original)
            if proc.returncode != 0:
                killed += 1
                db.set_result(item.job_id, WorkResult(worker_outcome=WorkerOutcome.NORMAL,
                                                      test_outcome=TestOutcome.KILLED,
                                                      output=proc.stdout[-2000:], diff=result.diff))
    return len(survivors), killed


def report(session, module, work):
    out = subprocess.run(["cosmic-ray", "dump", str(session)], capture_output=True, text=True, check=True).stdout
    killed = survived = skipped = sampled_out = incompetent = 0
    sample = None
    survivors = []
    source = (work / module).read_text().splitlines() if (work / module).exists() else []
    for line in out.splitlines():
        job, result = json.loads(line)
        if not result:
            continue
        if result.get("worker_outcome") == "skipped":
            if (result.get("output") or "").startswith("not in the sample"):
                sampled_out += 1
                sample = result["output"]
            else:
                skipped += 1
            continue
        outcome = result.get("test_outcome")
        if outcome == "killed":
            killed += 1
        elif outcome == "survived":
            survived += 1
            for m in job["mutations"]:
                lineno = m["start_pos"][0]
                text = source[lineno - 1].strip() if lineno <= len(source) else ""
                survivors.append(f"{m['module_path']}:{lineno}: {m['operator_name']} "
                                 f"(occurrence {m['occurrence']}): {text}")
        else:
            incompetent += 1
    run = killed + survived
    lines = [f"mutation score of {module} with {len(FAST_TESTS)} test files: "
             f"{killed}/{run} killed ({100 * killed / run if run else 0:.1f}%), {survived} survived, "
             f"{skipped} left out (bitwise and shift operators), {incompetent} incompetent or timed out"
             + (f", {sampled_out} {sample}" if sampled_out else ""),
             "", "surviving mutants:"] + survivors
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--module", action="append", help="module to mutate (default thickflow_events/laws.py)")
    ap.add_argument("--all-operators", action="store_true", help="also run the bitwise and shift mutants")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--sample", type=int, default=1, metavar="K",
                    help="run only every K-th mutant (a deterministic sample; default: all)")
    ap.add_argument("--resume", action="store_true", help="go on with the session kept in --keep")
    ap.add_argument("--recheck", action="store_true",
                    help="run the survivors of the session kept in --keep against the tests as they are now")
    ap.add_argument("--keep", help="folder to keep the copy and the sessions in")
    args = ap.parse_args(argv)
    if shutil.which("cosmic-ray") is None:
        sys.exit("cosmic-ray is not installed: pip install cosmic-ray")
    modules = args.module or ["thickflow_events/laws.py"]
    work = pathlib.Path(args.keep) if args.keep else pathlib.Path(tempfile.mkdtemp(prefix="tfe-mutation-"))
    env = dict(os.environ, HYPOTHESIS_PROFILE="mutation", PYTHONPATH=str(work))
    if not (args.report_only or args.resume or args.recheck):
        if (work / "thickflow_events").exists():
            shutil.rmtree(work / "thickflow_events")
        copy_repo(work)
    for module in modules:
        name = pathlib.Path(module).stem
        session = work / f"session-{name}.sqlite"
        cfg = work / f"cosmic-ray-{name}.toml"
        if args.recheck:
            n, killed = recheck(session, module, work, env)
            print(f"{module}: {killed} of {n} survivors killed by the tests as they are now")
        elif not args.report_only:
            if not args.resume:
                cfg.write_text(config(module, FAST_TESTS, args.timeout))
                session.unlink(missing_ok=True)
                subprocess.run(["cosmic-ray", "init", str(cfg), str(session)], cwd=work, env=env, check=True)
                if not args.all_operators:
                    print(f"{module}: left out {skip_trivial(session)} bitwise and shift mutants")
                subprocess.run(["cosmic-ray", "baseline", str(cfg)], cwd=work, env=env, check=True)
            if args.sample > 1:
                print(f"{module}: {keep_sample(session, args.sample)} mutants in the sample")
            subprocess.run(["cosmic-ray", "exec", str(cfg), str(session)], cwd=work, env=env, check=True)
        text = report(session, module, work)
        (HERE / f"mutation-{name}.txt").write_text(text)
        print(text)


if __name__ == "__main__":
    main()
