"""Timing of the fault isolation methods (fdi_drake.fdi.isolation).

    python benchmarks/bench_isolation.py [--quick] [--max-exhaustive SECONDS]

For n = 34 (PAPER_TRUE nominal) and synthetic vectors (n = 120, 200) a k-parameter fault
is injected so that QS-FI reaches level k; each method is timed (median of repeats).
`exhaustive` evaluates sum_{j<=k} C(n, j) subsets; it is run only where one call is
estimated (from that count and the measured cost per subset) to take less than the budget.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import time

import numpy as np

try:
    import fdi_drake  # noqa: F401
except ImportError:   # run from a checkout: put the repository root on the path
    sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from fdi_drake.fdi.isolation import _exhaustive_reference, isolate  # noqa: E402
from fdi_drake.models.uuv3dof.parameters import PAPER_TRUE  # noqa: E402

EPS = 0.05


def median_time(fn, repeats, warmup=True):
    if warmup:
        fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def subsets(n, k):
    """Subsets exhaustive QS-FI evaluates to reach level k (levels 1..k)."""
    return sum(math.comb(n, j) for j in range(1, k + 1))


def work(n, k):
    """Cost model of exhaustive: a subset of size j costs about j + 3 array operations."""
    return sum(math.comb(n, j) * (j + 3) for j in range(1, k + 1))


def paper_case(k, rng):
    """PAPER_TRUE scaled, with k of its non-zero parameters changed by 50 % (and tiny
    noise), such that QS-FI isolates exactly those k at level k."""
    nonzero = np.flatnonzero(PAPER_TRUE)
    for _ in range(1000):
        faulty = rng.choice(nonzero, k, replace=False)
        h = PAPER_TRUE.copy()
        h[faulty] *= rng.choice([0.5, 1.5], size=k)
        h = 2.3 * h * (1.0 + 1e-6 * rng.normal(size=h.size))
        r = isolate(PAPER_TRUE, h, "fast", EPS, k)
        if r.k == k and np.array_equal(r.faulty, np.sort(faulty)):
            return PAPER_TRUE, h
    raise RuntimeError(f"no paper case found for k={k}")


def synthetic_case(n, k, rng):
    """Random nominal (30 % zeros) and a scaled estimate with a k-parameter fault."""
    for _ in range(1000):
        x = rng.uniform(1.0, 5.0, size=n) * rng.choice([-1.0, 1.0], size=n)
        x[rng.random(n) < 0.3] = 0.0
        faulty = rng.choice(np.flatnonzero(np.abs(x) > 2.5), k, replace=False)
        h = x.copy()
        h[faulty] *= rng.choice([0.4, 1.8], size=k)
        h = 0.7 * h * (1.0 + 1e-6 * rng.normal(size=n))
        r = isolate(x, h, "fast", EPS, k)
        if r.k == k and np.array_equal(r.faulty, np.sort(faulty)):
            return x, h
    raise RuntimeError(f"no synthetic case found for n={n}, k={k}")


def fmt(seconds):
    if seconds is None:
        return "-"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.0f} us"
    if seconds < 1.0:
        return f"{seconds * 1e3:.2f} ms"
    return f"{seconds:.2f} s"


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="fewer repeats and a 10 s budget for one exhaustive call")
    parser.add_argument("--max-exhaustive", type=float, default=None,
                        help="budget in seconds for one exhaustive call (default 60)")
    args = parser.parse_args(argv)
    budget = args.max_exhaustive or (10.0 if args.quick else 60.0)
    fast_repeats = 30 if args.quick else 300
    rng = np.random.default_rng(20261212)

    cases = [("paper", 34, k) for k in range(1, 6)]
    cases += [("synthetic", n, k) for n in (120, 200) for k in (1, 2, 3, 4, 5, 6, 8)]
    print(f"QS-FI timing, eps = {EPS}, k_max = k; median per call "
          f"({'quick' if args.quick else 'full'} mode, exhaustive budget {budget:g} s)\n")
    header = (f"{'case':<10}{'n':>4}{'k':>3}{'subsets':>20}  {'exhaustive':>28}"
              f"{'fast':>11}{'relative':>11}{'speedup':>11}")
    print(header)
    print("-" * len(header))
    per_unit = None            # seconds per unit of `work`, from the largest run so far
    measured = 0
    times_34_5 = None
    for label, n, k in cases:
        x, h = paper_case(k, rng) if label == "paper" else synthetic_case(n, k, rng)
        count = subsets(n, k)
        t_fast = median_time(lambda: isolate(x, h, "fast", EPS, k), fast_repeats)
        t_rel = median_time(lambda: isolate(x, h, "relative", EPS, k), fast_repeats)
        estimate = per_unit * work(n, k) if per_unit is not None else 0.0
        if estimate <= budget:
            warm = estimate < 1.0
            reps = 1 if estimate > 1.0 else (3 if args.quick else 10)
            t_exh = median_time(lambda: isolate(x, h, "exhaustive", EPS, k), reps, warm)
            assert isolate(x, h, "exhaustive", EPS, k) == isolate(x, h, "fast", EPS, k)
            if work(n, k) >= measured:
                per_unit, measured = t_exh / work(n, k), work(n, k)
            ratio = t_exh / t_fast
            exh_text, speedup = fmt(t_exh), f"{ratio:,.0f}x" if ratio >= 10 else f"{ratio:.2f}x"
            if (n, k) == (34, 5):
                times_34_5, case_34_5 = (t_exh, t_fast), (x, h)
        else:
            exh_text, speedup = f"skipped (est. {estimate:,.0f} s)", "-"
        print(f"{label:<10}{n:>4}{k:>3}{count:>20,}  {exh_text:>28}{fmt(t_fast):>11}"
              f"{fmt(t_rel):>11}{speedup:>11}")
        sys.stdout.flush()
    if per_unit is not None:
        print(f"\nexhaustive cost per subset of size 5 (largest run): {per_unit * 8e9:.0f} ns")
    if times_34_5 is not None:
        t_exh_34_5, fast_34_5 = times_34_5
        print(f"speedup fast vs exhaustive at n = 34, k = 5: {t_exh_34_5 / fast_34_5:,.0f}x")
        # What a 1000x target there asks for, against the fixed cost of any call: checking
        # the arguments and answering at k = 0 (no fault), and one small numpy operation.
        t_floor = median_time(lambda: isolate(PAPER_TRUE, 2.3 * PAPER_TRUE, "fast"),
                              10 * fast_repeats)
        t_op = median_time(lambda: np.add(PAPER_TRUE, PAPER_TRUE), 10 * fast_repeats)
        print(f"1000x at n = 34, k = 5 means {fmt(t_exh_34_5 / 1000)} per call; a call that "
              f"answers k = 0 takes {fmt(t_floor)} (input checks and one test), one small "
              f"numpy operation {t_op * 1e6:.1f} us")
        # The paper's Algorithms 1-2 as printed: one projection per subset, in a loop.
        x, h = case_34_5
        t_loop = median_time(lambda: _exhaustive_reference(x, h, EPS, 5), 1, warmup=False)
        print(f"literal per-subset loop (Algorithms 1-2 as printed) at n = 34, k = 5: "
              f"{fmt(t_loop)}; fast is {t_loop / fast_34_5:,.0f}x faster")


if __name__ == "__main__":
    main()
