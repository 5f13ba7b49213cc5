"""`fdi-drake analyze` of one 2 h REMUS 100 log (issue 17: under 60 s on this machine,
memory as for the other models): wall time and peak RSS of the whole command in a fresh
process, and the replay's own wall time from its summary.

    python benchmarks/bench_remus100_analyze.py [--log LOG] [--scenario FILE] [--repeats 3]

Each repeat is one `python -m fdi_drake.app.cli analyze --quiet` in its own subprocess
(outputs in a temporary folder, removed), measured as `bench_memory.py` measures runs;
prints each repeat and the medians. The first repeat includes numba's cache check; the
kernels are compiled beforehand so that no repeat pays for compiling them.
"""

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from bench_memory import _peak_of

ROOT = Path(__file__).resolve().parents[1]
LOG = ROOT.parent / "shared" / "logs" / "remus100" / "stern_0.5_at_3600.csv.gz"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--log", type=Path, default=LOG)
    parser.add_argument("--scenario", type=Path, default=ROOT / "scenarios" / "remus100.yaml")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    if not args.log.is_file():
        raise SystemExit(f"bench_remus100_analyze: no log {args.log} (give --log)")
    subprocess.run([sys.executable, "-c", "from fdi_drake.models import get_model;"
                    "get_model('remus100').warm_up()"], cwd=ROOT, check=True)
    cli = [sys.executable, "-m", "fdi_drake.app.cli", "analyze", str(args.log),
           "--scenario", str(args.scenario), "--quiet"]
    walls, peaks, replays = [], [], []
    for k in range(args.repeats):
        with tempfile.TemporaryDirectory(prefix="bench_remus100.") as tmp:
            peak, wall, done = _peak_of(cli + ["--out", str(Path(tmp) / "out")], ROOT)
            if done.returncode != 0:
                raise SystemExit(f"bench_remus100_analyze: analyze failed: "
                                 f"{done.stderr.strip()}")
            summary = json.loads((Path(tmp) / "out" / "summary.json").read_text())
        walls.append(wall)
        peaks.append(peak)
        replays.append(summary["wall_time_s"])
        print(f"repeat {k + 1}: wall {wall:.1f} s (replay {summary['wall_time_s']:.1f} s), "
              f"peak RSS {peak:.0f} MB", flush=True)
    print(f"{args.log.name}: median wall {statistics.median(walls):.1f} s (target 60 s), "
          f"replay {statistics.median(replays):.1f} s, peak RSS {statistics.median(peaks):.0f} MB")


if __name__ == "__main__":
    main()
