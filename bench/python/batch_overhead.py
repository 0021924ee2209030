#!/usr/bin/env python3
"""The Python package's overhead on a batch: evaluate_batch of N vehicle designs
from Python against the same batch timed inside C++ (no Python in the loop).

The two alternate in one process, `--repeats` times each, so host noise hits
both alike; the figure is the ratio of the medians.

    PYTHONPATH=build/python python3 bench/python/batch_overhead.py [--designs 1000] [--threads 2]
"""
import argparse
import os
import statistics
import time

import numpy as np

import railopt

HERE = os.path.dirname(os.path.abspath(__file__))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=1000)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=7)
    args = parser.parse_args()
    model = railopt.Model(os.path.join(HERE, "..", "..", "studies", "vehicle.toml"),
                          sets=["control.law=local"])
    rng = np.random.default_rng(1)
    designs = np.column_stack([rng.uniform(0.0, 30000.0, args.designs),
                               rng.uniform(0.0, 3000.0, args.designs)])
    keys = ["control.cv", "control.ca"]
    python_s, cpp_s = [], []
    model.evaluate_batch(designs[:20], keys, threads=args.threads)  # warm up
    for _ in range(args.repeats):
        start = time.perf_counter()
        model.evaluate_batch(designs, keys, threads=args.threads)
        python_s.append(time.perf_counter() - start)
        cpp_s.append(model._engine.time_batch_in_cpp(designs, keys, args.threads))
    py, cpp = statistics.median(python_s), statistics.median(cpp_s)
    print(f"{args.designs} vehicle designs, {args.threads} threads, {args.repeats} repeats each:")
    print(f"  evaluate_batch from Python  median {py:.4f} s  (min {min(python_s):.4f})")
    print(f"  the same batch in C++       median {cpp:.4f} s  (min {min(cpp_s):.4f})")
    print(f"  Python / C++ = {py / cpp:.4f}  ({100 * (py / cpp - 1):+.2f} %)")


if __name__ == "__main__":
    main()
