"""What the Python face costs over the Rust call: `Vehicle.aero` over the 10⁴ conditions of
the `aero` criterion bench's "study: 10^4 scattered conditions" (`cargo bench -p ahv --bench
aero -- scattered`), and the per-call overhead of a single condition.

    python crates/ahv-py/bench/aero_overhead.py [--rust-ms T]

With `--rust-ms` (the criterion median, ms) it prints the relative overhead.
"""

import argparse
import time

import numpy as np

import ahv


def best(f, runs):
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return min(times), float(np.median(times))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--rust-ms", type=float)
    parser.add_argument("--runs", type=int, default=7)
    args = parser.parse_args()
    v = ahv.Vehicle.default()
    i = np.arange(10_000)
    mach = 6.0 + 6.0 * (i % 100) / 99.0
    alpha = np.radians(-5.0 + 15.0 * (i // 100) / 99.0)
    v.aero(8.0, 0.0, viscous=False)  # builds and caches the panel model
    lo, med = best(lambda: v.aero(mach, alpha, 0.0, viscous=False), args.runs)
    print(f"Vehicle.aero, 10^4 conditions, inviscid: min {1e3 * lo:.1f} ms, median {1e3 * med:.1f} ms")
    one_lo, one_med = best(lambda: v.aero(8.0, 0.05, viscous=False), 200)
    print(f"Vehicle.aero, one condition: min {1e6 * one_lo:.0f} µs, median {1e6 * one_med:.0f} µs")
    if args.rust_ms:
        print(f"overhead over the Rust call: {100 * (med / (args.rust_ms / 1e3) - 1):+.2f} % (median vs median)")


if __name__ == "__main__":
    main()
