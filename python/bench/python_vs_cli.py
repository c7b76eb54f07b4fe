"""Benchmark: Python's overhead on the paper sweep against the CLI, and a sweep on two Dask
workers against one. Alternating runs, medians, ratios from this one run (machines here are
shared and noisy). Usage: python python/bench/python_vs_cli.py path/to/ballpass [repeats]"""

import json
import statistics
import subprocess
import sys
import time

import ballpass


def paper_sweep_overhead(cli: str, repeats: int) -> None:
    s = ballpass.Scenario()
    c, p = [], []
    for _ in range(repeats):
        out = subprocess.run([cli, "sweep", "--json"], capture_output=True, text=True, check=True)
        c.append(json.loads(out.stdout)["elapsed_s"])
        t = time.perf_counter()
        ballpass.sweep(s)
        p.append(time.perf_counter() - t)
    mc, mp = statistics.median(c), statistics.median(p)
    print(f"paper sweep (91 speeds, 500-5000 rpm): CLI {mc:.3f} s, Python {mp:.3f} s "
          f"(medians of {repeats}); Python/CLI = {mp / mc:.3f}")


def dask_speedup(repeats: int) -> None:
    from distributed import Client, LocalCluster

    s = ballpass.Scenario()
    args = dict(start=500, stop=5000, step=25, settle=0.5, record=1.0)
    times = {}
    for n in (1, 2):
        with LocalCluster(host="127.0.0.1", n_workers=n, threads_per_worker=1,
                          processes=True, dashboard_address=None, silence_logs=40) as cluster, \
                Client(cluster) as client:
            ballpass.sweep(s, client=client, start=1000, stop=1100, step=50)  # warm the workers
            t = []
            for _ in range(repeats):
                t0 = time.perf_counter()
                ballpass.sweep(s, client=client, **args)
                t.append(time.perf_counter() - t0)
            times[n] = statistics.median(t)
    print(f"sweep of 181 speeds on Dask: 1 worker {times[1]:.2f} s, 2 workers {times[2]:.2f} s "
          f"(medians of {repeats}); speed-up {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    cli = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    paper_sweep_overhead(cli, repeats)
    dask_speedup(max(3, repeats // 2))
