#!/usr/bin/python3
"""Speed of `import ehtm` against the C++ it calls (printed, never asserted):
the Python overhead per arm.simulate call (the call's wall time against the
C++ run's own, measured inside the library in the same call), and the
throughput of 2 Python threads against 1 (the GIL is released while C++ runs).

    PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py
"""
import statistics
import threading
import time

import ehtm

PROTOCOL = "experiments/examples/hybrid_standard_hold_90deg_viva.json"
arm = ehtm.Arm.from_file("models/viva_female_arm.json")

walls, inner = [], []
for _ in range(15):
    start = time.perf_counter()
    run = arm.simulate(PROTOCOL)
    walls.append(time.perf_counter() - start)
    inner.append(run.cpp_call_s)
w, c = statistics.median(walls), statistics.median(inner)
print("| case | Python call | the C++ call inside it (set-up and run) | overhead |")
print("|---|---|---|---|")
print(f"| arm.simulate, {PROTOCOL.split('/')[-1]} ({len(run.t)} rows, {run.steps} steps) "
      f"| {1e3 * w:.2f} ms | {1e3 * c:.2f} ms | {100 * (w - c) / c:.1f} % |")


def throughput(threads, calls=8):
    def work():
        for _ in range(calls // threads):
            arm.simulate(PROTOCOL)
    pool = [threading.Thread(target=work) for _ in range(threads)]
    start = time.perf_counter()
    for t in pool:
        t.start()
    for t in pool:
        t.join()
    return calls / (time.perf_counter() - start)


one, two = throughput(1), throughput(2)
print()
print("| threads | runs per second | ratio |")
print("|---|---|---|")
print(f"| 1 | {one:.1f} | 1.00 |")
print(f"| 2 | {two:.1f} | {two / one:.2f} |")
