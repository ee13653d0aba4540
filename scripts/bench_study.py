#!/usr/bin/python3
"""Speed of parameter studies (ehtm.study), printed, never asserted: samples
per second on 1 and 2 threads here (a study without --scheduler) and their
ratio, and on Dask: an in-process LocalCluster of 2 threads (the default
before 2026-12-24, the baseline) reached as a scheduler; each one's overhead
per sample against a plain in-process loop over the same samples (the same
C++ call per sample); the projected time of the bundled study
(experiments/sensitivity/study.json) on 2, 64 and 1,024 cores from the
measured cost per sample. Usage: PYTHONPATH=build/python bench_study.py [N]"""

import concurrent.futures
import math
import os
import sys
import tempfile
import time

from ehtm import study

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
STUDY = os.path.join(ROOT, "experiments", "sensitivity", "study.json")


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 384
    s = study.read_study(STUDY)
    samples = study.make_samples(s, s["quick_size"])[:n]
    with tempfile.TemporaryDirectory() as tmp:
        base = study.prepare_base(s, tmp, lambda line: None)
        chunk = [(i, list(v)) for i, v in enumerate(samples)]
        study.run_chunk(base, s["parameters"], s["outputs"], chunk[:1])  # warm: the base arm
        loop = math.inf
        for _ in range(2):  # best of two
            t0 = time.perf_counter()
            study.run_chunk(base, s["parameters"], s["outputs"], chunk)
            loop = min(loop, time.perf_counter() - t0)
    per_sample = loop / n
    rows = [("plain loop (in process, 1 core)", loop, n / loop, math.nan, 0.0)]
    rates = {}

    def best_of_two(name, run, threads):
        t = None
        for _ in range(2):
            with tempfile.TemporaryDirectory() as tmp:
                base = study.prepare_base(s, tmp, lambda line: None)
                pending = [(i, list(v)) for i, v in enumerate(samples)]
                r = run(base, pending, os.path.join(tmp, "r.csv.part"))
            t = r if t is None or r["run_s"] < t["run_s"] else t
        rates[name] = n / t["run_s"]
        rows.append((name, t["run_s"], rates[name], t.get("cluster_s", math.nan),
                     (t["run_s"] * threads - loop) / loop))

    for threads in (1, 2):
        best_of_two(f"{threads} thread(s) here", lambda base, pending, partial: study._run_here(
            s, base, pending, partial, {}, threads, False, lambda line: None), threads)

    def on_dask(base, pending, partial):
        from distributed import Client, LocalCluster
        t0 = time.monotonic()
        with LocalCluster(n_workers=1, threads_per_worker=2, processes=False, host="127.0.0.1",
                          protocol="tcp://", dashboard_address=None) as cluster, \
                Client(cluster) as client:
            connecting = concurrent.futures.Future()
            connecting.set_result((client, "a LocalCluster", time.monotonic() - t0))
            return study._run_on_dask(s, base, pending, partial, {}, connecting, False,
                                      lambda line: None)

    best_of_two("Dask, in-process LocalCluster, 2 threads", on_dask, 2)
    print(f"ehtm.study on the bundled study's base ({n} samples of its design; chunks of "
          f"{s['chunk_size']})\n")
    print("| run | wall (s) | samples/s | cluster reached in (s) | overhead per sample |")
    print("|---|---|---|---|---|")
    for name, wall, rate, start, overhead in rows:
        print(f"| {name} | {wall:.2f} | {rate:.1f} | "
              f"{'' if math.isnan(start) else '%.2f' % start} | {100 * overhead:+.1f} % |")
    ratio = rates["2 thread(s) here"] / rates["1 thread(s) here"]
    print(f"\n2 threads / 1 thread here: {ratio:.2f} (the overhead column is the threads' "
          "total time against the loop's)")
    total = s["size"] * (len(s["parameters"]) + 2)
    print(f"\nThe bundled study: {total} samples at {1000 * per_sample:.1f} ms each "
          "(measured here), projected:")
    print("| cores | time |\n|---|---|")
    for cores in (2, 64, 1024):
        chunks = math.ceil(total / s["chunk_size"])
        rounds = math.ceil(chunks / cores)
        seconds = rounds * s["chunk_size"] * per_sample
        print(f"| {cores} | {seconds:.1f} s ({seconds / 60:.1f} min) |")
    print("\n(each core runs whole chunks: past ~1,000 cores the study's "
          f"{math.ceil(total / s['chunk_size'])} chunks, not the cores, set the time; the "
          "cluster's start-up and the equilibria, found once, are not included)")


if __name__ == "__main__":
    main()
