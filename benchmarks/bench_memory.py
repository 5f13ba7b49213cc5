"""Peak memory of long runs: `fdi-drake run` of the paper study at several durations,
and with --analyze also `fdi-drake analyze` of each run's log exported to CSV.

    python benchmarks/bench_memory.py [--hours 1 4 24] [--scenario FILE] [--code DIR]
                                      [--analyze]

Each duration is one `python -m fdi_drake.app.cli run --quiet` in its own subprocess (the
scenario copied with `duration` changed, outputs in a temporary folder), so its peak
resident set size is the child's alone: read from resource.getrusage(RUSAGE_CHILDREN)
after it exits. Prints peak RSS, wall time and simulated seconds per wall second (the
summary's simulation time; the wall time includes writing logs.npz and the figures).
--code runs another checkout of the package (e.g. an unpacked `git archive` of another
commit) to compare before and after on one machine.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]


def _peak_of(command, code):
    """(peak RSS in MB, wall s, completed process) of a command in a fresh process."""
    # RUSAGE_CHILDREN is the maximum over waited-for children, so run it from a one-run
    # parent that reports its own child's peak.
    probe = ("import resource, subprocess, sys;"
             "r = subprocess.run(sys.argv[1:]).returncode;"
             "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss);"
             "sys.exit(r)")
    start = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", probe, *command], cwd=code,
                          capture_output=True, text=True,
                          env={**os.environ, "PYTHONPATH": str(code)})
    wall = time.perf_counter() - start
    peak_mb = int(done.stdout.split()[-1]) / 1024.0 if done.returncode == 0 else None
    return peak_mb, wall, done


def measure(code, scenario_file, hours, analyze=False):
    """(peak RSS in MB, wall s, simulated s per wall s of the simulation) of one run, and
    with `analyze` the same three of `fdi-drake analyze` of its log as CSV (else None)."""
    spec = yaml.safe_load(Path(scenario_file).read_text())
    spec["duration"] = 3600.0 * hours
    cli = [sys.executable, "-m", "fdi_drake.app.cli"]
    with tempfile.TemporaryDirectory(prefix="bench_memory.") as tmp:
        scenario = Path(tmp) / "scenario.yaml"
        scenario.write_text(yaml.safe_dump(spec, sort_keys=False))
        out = Path(tmp) / "out"
        peak, wall, done = _peak_of(cli + ["run", str(scenario), "--out", str(out), "--quiet"],
                                    code)
        if done.returncode != 0:
            raise SystemExit(f"bench_memory: {hours} h run failed: {done.stderr.strip()}")
        summary = json.loads((out / "summary.json").read_text())
        run = (peak, wall, spec["duration"] / summary["wall_time_s"])
        if not analyze:
            return run, None
        log = Path(tmp) / "log.csv"
        subprocess.run(cli + ["export", str(out / "logs.npz"), "--scenario", str(scenario),
                              "--out", str(log)], cwd=code, check=True, capture_output=True,
                       env={**os.environ, "PYTHONPATH": str(code)})
        (out / "logs.npz").unlink()  # the disk the temporary folder is on is not endless
        peak, wall, done = _peak_of(cli + ["analyze", str(log), "--scenario", str(scenario),
                                           "--out", str(Path(tmp) / "an"), "--quiet"], code)
        if done.returncode != 0:
            raise SystemExit(f"bench_memory: {hours} h analysis failed: {done.stderr.strip()}")
        summary = json.loads((Path(tmp) / "an" / "summary.json").read_text())
        return run, (peak, wall, spec["duration"] / summary["wall_time_s"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hours", type=float, nargs="+", default=[1.0, 4.0, 24.0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper_3dof.yaml"))
    parser.add_argument("--code", default=str(ROOT), help="checkout to run (default: this one)")
    parser.add_argument("--analyze", action="store_true",
                        help="also analyse each run's log (exported to CSV)")
    args = parser.parse_args()
    print(f"code: {args.code}; scenario: {args.scenario}")
    for hours in args.hours:
        run, analysis = measure(Path(args.code).resolve(), args.scenario, hours, args.analyze)
        for label, (rss, wall, rate) in (("run", run), ("analyze", analysis)) if analysis \
                else (("run", run),):
            print(f"{hours:5g} h {label:8s}: peak RSS {rss:7.0f} MB   wall {wall:7.1f} s   "
                  f"{rate:5.0f} sim s/wall s", flush=True)


if __name__ == "__main__":
    main()
