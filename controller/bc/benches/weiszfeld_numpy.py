#!/usr/bin/env python3
"""Weiszfeld geometric median with the Vardi-Zhang fix, in numpy.

The same algorithm as lava_bc::weiszfeld::geometric_median (start at the
coordinate-wise mean, stop when the step is below EPS or after MAXIT
iterations), used by `cargo bench -p lava-bc` as a baseline.

usage: weiszfeld_numpy.py POINTS.npy EPS MAXIT REPEATS MEDIAN_OUT.npy
prints one JSON line: {"time_s": best-of-REPEATS seconds, "iterations": ..., "final_step": ...}
exit status 3 when numpy cannot be imported.
"""
import json
import sys
import time

try:
    import numpy as np
except ImportError as e:  # reported by the Rust bench, which skips the comparison
    print(json.dumps({"error": f"numpy import failed: {e}"}))
    sys.exit(3)


def geometric_median(points, eps, maxit):
    x = points.mean(axis=0)
    scale = max(1.0, float(np.abs(points).max()))
    coincide = 1e-12 * scale
    step = np.inf
    it = 0
    while it < maxit:
        it += 1
        d = np.sqrt(((points - x) ** 2).sum(axis=1))
        on = d <= coincide
        w = np.where(on, 0.0, 1.0 / np.where(on, 1.0, d))
        wsum = w.sum()
        if wsum == 0.0:
            step = 0.0
            break
        num = w @ points
        eta = int(on.sum())
        if eta == 0:
            nxt = num / wsum
        else:
            r = np.linalg.norm(num - wsum * x)
            if r <= eta:
                step = 0.0
                break
            keep = eta / r
            nxt = (1.0 - keep) * (num / wsum) + keep * x
        step = float(np.linalg.norm(nxt - x))
        x = nxt
        if step < eps:
            break
    return x, it, step


def main():
    path, eps, maxit, repeats, out = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
    points = np.load(path)
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        x, it, step = geometric_median(points, eps, maxit)
        best = min(best, time.perf_counter() - t0)
    np.save(out, x)
    print(json.dumps({"time_s": best, "iterations": it, "final_step": step}))


if __name__ == "__main__":
    main()
