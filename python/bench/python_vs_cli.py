"""Benchmark: Python's overhead on the paper sweep against the CLI, a sweep and a map on two
Dask workers against one, and the map on Dask against the same map on local threads. Alternating runs, medians, ratios from this one run (machines here are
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


def map_speedup(repeats: int) -> None:
    """A 40 × 64 speed–clearance map (8 chunks of 8 rows) on a 1-worker and a 2-worker
    LocalCluster, both open, runs alternating; beside it the same map on 1 and 2 local
    threads (no Dask)."""
    from distributed import Client, LocalCluster

    s = ballpass.Scenario()
    args = dict(
        x=("operation.shaft_speed_rpm", 2000, 4000, 40),
        y=("geometry.radial_clearance_m", 0.0, 8e-6, 64),
        settle=0.3,
        record=0.5,
    )
    small = dict(args, x=("operation.shaft_speed_rpm", 2000, 4000, 2))
    kw = dict(host="127.0.0.1", threads_per_worker=1, processes=True,
              dashboard_address=None, silence_logs=40)
    with LocalCluster(n_workers=1, **kw) as c1, Client(c1) as one, \
            LocalCluster(n_workers=2, **kw) as c2, Client(c2) as two:
        for c in (one, two):
            ballpass.map(s, client=c, **small)  # warm the workers
        runs = {"1 worker": [], "2 workers": [], "1 thread": [], "2 threads": []}
        reference = None
        for _ in range(repeats):
            for name, call in (
                ("1 worker", lambda: ballpass.map(s, client=one, **args)),
                ("2 workers", lambda: ballpass.map(s, client=two, **args)),
                ("1 thread", lambda: ballpass.map(s, threads=1, **args)),
                ("2 threads", lambda: ballpass.map(s, threads=2, **args)),
            ):
                t0 = time.perf_counter()
                r = call()
                runs[name].append(time.perf_counter() - t0)
                key = json.dumps([[p["amplitude_at_bpf_m"].tolist(), p["periodicity"]]
                                  for p in r["points"]])
                assert reference in (None, key), f"{name}: a different map"
                reference = key
    m = {k: statistics.median(v) for k, v in runs.items()}
    steps = r["steps"]
    print(f"map 40 x 64 ({steps:.3e} RK4 steps), medians of {repeats}: "
          + ", ".join(f"{k} {v:.2f} s" for k, v in m.items()))
    print(f"  Dask speed-up 2 vs 1 workers {m['1 worker'] / m['2 workers']:.2f}x; "
          f"threads 2 vs 1 {m['1 thread'] / m['2 threads']:.2f}x; "
          f"Dask 2 workers / 2 threads {m['2 workers'] / m['2 threads']:.3f}; "
          f"all four maps identical")


if __name__ == "__main__":
    cli = sys.argv[1]
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 7
    paper_sweep_overhead(cli, repeats)
    dask_speedup(max(3, repeats // 2))
    map_speedup(max(3, repeats // 2))
