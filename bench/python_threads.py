"""Speed of the Python module (docs/performance.md, "Python module"): ten seeds of a scenario
run one after the other, then on a thread pool of every core, from the same process; and one
run with its time-series table made.

    PYTHONPATH=build/python python3 bench/python_threads.py [SCENARIO] [--repeats N]
"""

import argparse
import os
import time
from concurrent.futures import ThreadPoolExecutor

import armsim


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="scenarios/paper_square_sensor_errors.yaml")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats (default 3)")
    args = ap.parse_args()
    workers = os.cpu_count() or 1
    seeds = range(1, 11)
    armsim.run(args.scenario)  # warm: files cached, pages touched
    print(f"{args.scenario}, 10 seeds, {workers} cores")
    for _ in range(args.repeats):
        t = time.perf_counter()
        for s in seeds:
            armsim.run(args.scenario, seed=s)
        seq = time.perf_counter() - t
        t = time.perf_counter()
        with ThreadPoolExecutor(workers) as pool:
            list(pool.map(lambda s: armsim.run(args.scenario, seed=s), seeds))
        par = time.perf_counter() - t
        t = time.perf_counter()
        armsim.run(args.scenario).timeseries
        one = time.perf_counter() - t
        print(f"  sequential {seq:.2f} s, {workers} threads {par:.2f} s ({seq / par:.2f}x); "
              f"one run with its timeseries array {one * 1000:.0f} ms")


if __name__ == "__main__":
    main()
