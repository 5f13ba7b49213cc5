"""Cost of the BlueROV2 Heavy kernels: first call (compile or cache load) and per call,
plain numpy reference vs numba.

    python benchmarks/bench_kernels.py [--cold] [--calls 20000]

--cold compiles into a fresh numba cache directory (the first run after a clone);
without it the first call loads the cache that earlier runs wrote.
"""

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def per_call(fn, calls):
    start = time.perf_counter()
    for _ in range(calls):
        fn()
    return (time.perf_counter() - start) / calls


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cold", action="store_true")
    parser.add_argument("--calls", type=int, default=20000)
    args = parser.parse_args(argv)
    if args.cold:
        os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="numba-cold-")

    import numpy as np

    from fdi_drake.models import reference_nsaid_rates
    from fdi_drake.models.bluerov2_heavy import MODEL, kernels

    rng = np.random.default_rng(0)
    theta = MODEL.theta_true * (1 + 0.1 * rng.uniform(-1, 1, MODEL.num_parameters))
    q = MODEL.normalize_q(np.concatenate([rng.normal(size=3), rng.normal(size=4)]))
    v, xi = 0.3 * rng.normal(size=6), rng.uniform(-1, 1, 8)
    vhat = v + 0.01 * rng.normal(size=6)
    gains = MODEL.gain_vector(MODEL.default_gains)

    def numpy_acceleration():
        force = -MODEL.regressor(np.zeros(6), v, q, xi) @ theta
        return np.linalg.solve(MODEL.mass_matrix(theta), force)

    cases = {
        "acceleration": (numpy_acceleration, lambda: MODEL.acceleration(theta, q, v, xi),
                         lambda: kernels.acceleration(theta, q, v, xi, v)),
        "nsaid_rates": (lambda: reference_nsaid_rates(MODEL, gains, q, v, xi, vhat, theta),
                        lambda: MODEL.nsaid_rates(gains, q, v, xi, vhat, theta),
                        lambda: kernels.nsaid_rates(gains, q, v, xi, vhat, theta)),
        "kinematics": (None, lambda: MODEL.kinematics(q, v), lambda: kernels.kinematics(q, v)),
    }
    print(f"numba cache: {'fresh (cold compile)' if args.cold else 'default (warm if run before)'}")
    print(f"{'kernel':14s} {'first call':>11s} {'numpy':>10s} {'method':>10s} {'njit':>10s}")
    for name, (reference, method, raw) in cases.items():
        start = time.perf_counter()
        raw()
        first = time.perf_counter() - start
        ref = (f"{per_call(reference, args.calls // 10) * 1e6:8.1f}us" if reference
               else f"{'-':>10s}")
        print(f"{name:14s} {first:10.3f}s {ref} {per_call(method, args.calls) * 1e6:8.2f}us "
              f"{per_call(raw, args.calls) * 1e6:8.2f}us")
    print("method = the VehicleModel method (with its float64 conversions); njit = the kernel")


if __name__ == "__main__":
    main()
