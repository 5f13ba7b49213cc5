"""What `fdi-drake analyze` found in each of several logs, as one markdown table on stdout:

    python tools/summarize_analyses.py [--fault-time T] [--title TEXT] DIR [DIR ...]

DIR is an analyze output folder (its summary.json). Per log: the detection onsets after
arming, the first one after the fault (T s into the log, when it has one), and the
component reports after arming: before T, after T (by the set of parts they name) and
the last one. What the REMUS 100's study tabulates (make analyze-remus100,
leave-one-out-remus100). --title makes the table a page: a heading, then the command.
Folders in several parents are labelled parent/name.
"""

import argparse
import json
import sys
from collections import Counter
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from fdi_drake.config.scenario_yaml import load_scenario  # noqa: E402


def summarize(folder, fault_time):
    summary = json.loads((Path(folder) / "summary.json").read_text())
    arm = load_scenario(Path(folder) / "scenario.yaml").detection.arm_time
    onsets = [d["time"] for d in summary["detections"] if d["time"] >= arm]
    reports = [r for r in summary["isolations"] if r["time"] >= arm]

    def parts(r):
        return ("{" + ", ".join(r["components"]) + "}" if r["component_status"] == "fault"
                else r["component_status"])

    split = fault_time if fault_time is not None else float("inf")
    before = Counter(parts(r) for r in reports if r["time"] <= split)
    after = Counter(parts(r) for r in reports if r["time"] > split)
    first = next((t for t in onsets if t > split), None)
    return {"log": Path(summary.get("log", folder)).name, "onsets": onsets,
            "first_after_fault": first, "before": before, "after": after,
            "last": parts(reports[-1]) if reports else "-"}


def counts(counter):
    return "; ".join(f"{n} {name}" for name, n in counter.most_common()) or "-"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+")
    parser.add_argument("--fault-time", type=float, default=None)
    parser.add_argument("--title", default=None, help="a heading above the table")
    args = parser.parse_args()
    if args.title:
        print(f"# {args.title}\n\nMade by `python tools/summarize_analyses.py` from each "
              f"log's `fdi-drake analyze` folder: the detection onsets after arming and "
              f"the component reports before and after the fault"
              + (f" ({args.fault_time:g} s)" if args.fault_time is not None else "") + ".\n")
    by_parent = len({Path(f).resolve().parent for f in args.folders}) > 1
    print("| analysis | log | onsets after arming | first after the fault | reports before "
          "the fault | reports after it | last report |")
    print("|---|---|---|---|---|---|---|")
    for folder in args.folders:
        s = summarize(folder, args.fault_time)
        onsets = ", ".join(f"{t:g}" for t in s["onsets"][:6]) + (
            f" (+{len(s['onsets']) - 6})" if len(s["onsets"]) > 6 else "") or "none"
        first = "-" if s["first_after_fault"] is None else f"{s['first_after_fault']:g} s"
        label = Path(folder).name
        if by_parent:
            label = f"{Path(folder).resolve().parent.name}/{label}"
        print(f"| {label} | {s['log']} | {onsets} | {first} | {counts(s['before'])} "
              f"| {counts(s['after'])} | {s['last']} |")


if __name__ == "__main__":
    main()
