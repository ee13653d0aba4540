#!/usr/bin/python3
"""A hostile round against the `ehtm` program: mutated inputs (the Python fuzz
test's mutations, written as files) for simulate, muscle, kistemaker, export,
import and report (a mutated model, or a run CSV with one cell replaced), and
for OpenSim models (a mutated .osim under model, simulate and geometry, a
mutated model protocol), for postures, a reach protocol and the export to
OpenSim, each run in an empty folder with its outputs in out/. Counts the
exit codes and fails on a signal, an exit code outside 0-3, a run past its
time limit, a NaN or inf in an output, or a file outside out/.

    /usr/bin/python3 scripts/hostile_round.py build/apps/ehtm [RUNS] [SEED]
"""

import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "tests", "data")


def values(rng):
    return [10 ** 30, -10 ** 30, 2 ** 63, "\ud800", float("nan"), float("inf"), None, True,
            [], {}, "", "../../escaped", "/dev/null", [[[[1]]]], {"unknown": 1}, 1e300, -1, 0,
            1e-12, 1e12, "0:0,1e-9:1", "x" * 5000]


def mutate(doc, rng):
    spots = []

    def walk(v, at):
        if isinstance(v, dict):
            for k in v:
                spots.append((at, k))
                walk(v[k], at + [k])
        elif isinstance(v, list):
            for i, x in enumerate(v):
                spots.append((at, i))
                walk(x, at + [i])
    walk(doc, [])
    at, key = rng.choice(spots)
    c = doc
    for k in at:
        c = c[k]
    c[key] = rng.choice(values(rng))
    return doc


def write(path, doc):
    text = json.dumps(doc, allow_nan=True)
    with open(path, "wb") as f:
        f.write(text.encode("utf-8", "surrogatepass"))


def main():
    ehtm = os.path.abspath(sys.argv[1])
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 200
    seed = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    rng = random.Random(seed)
    print(f"hostile round: {runs} runs, seed {seed}")
    load = lambda n: json.load(open(os.path.join(DATA, n)))
    # One run CSV for the report cases, made once.
    fixtures = tempfile.mkdtemp(prefix="hostile_fixtures_")
    run_csv = os.path.join(fixtures, "run.csv")
    subprocess.run([ehtm, "simulate", "--model", os.path.join(DATA, "two_muscle_arm.json"),
                    "--protocol", os.path.join(DATA, "two_muscle_protocol.json"),
                    "--out", run_csv], check=True, capture_output=True, timeout=60)
    cases = [
        ("simulate", "two_muscle_protocol.json",
         lambda f, o: ["simulate", "--model", os.path.join(DATA, "two_muscle_arm.json"),
                       "--protocol", f, "--out", o + "/run.csv"]),
        ("simulate-model", "two_muscle_arm.json",
         lambda f, o: ["simulate", "--model", f, "--protocol",
                       os.path.join(DATA, "two_muscle_protocol.json"), "--out", o + "/run.csv"]),
        ("muscle", "muscle.json",
         lambda f, o: ["muscle", "--params", f, "--lmtu", "0.3", "--duration", "0.1", "--out",
                       o + "/m.csv"]),
        ("kistemaker", "two_muscle_kistemaker.json",
         lambda f, o: ["kistemaker", "--quiet", "--protocol", f, "--source-model",
                       os.path.join(DATA, "two_muscle_arm.json"), "--target-model",
                       os.path.join(DATA, "two_muscle_arm.json"), "--out", o + "/k"]),
        ("export", "two_muscle_eps.json",
         lambda f, o: ["export", "lsdyna", "--model", os.path.join(DATA, "two_muscle_arm.json"),
                       "--eps", f, "--protocol", os.path.join(DATA, "two_muscle_kistemaker.json"),
                       "--out", o + "/deck"]),
        ("report-model", "two_muscle_arm.json",
         lambda f, o: ["report", run_csv, "--model", f, "--out", o + "/r.html"]),
        ("report-csv", None,
         lambda f, o: ["report", f, "--model", os.path.join(DATA, "two_muscle_arm.json"),
                       "--out", o + "/r.html"]),
        ("model-osim", "osim", lambda f, o: ["model", f]),
        ("simulate-osim", "osim",
         lambda f, o: ["simulate", "--model", f, "--protocol",
                       os.path.join(DATA, "osim", "pendulum_protocol.json"), "--out",
                       o + "/run.csv"]),
        ("simulate-osim-protocol", "arm26_protocol.json",
         lambda f, o: ["simulate", "--model", os.path.join(ROOT, "models", "opensim", "arm26.osim"),
                       "--protocol", f, "--out", o + "/run.csv"]),
        ("geometry-elbow", "two_muscle_arm.json",
         lambda f, o: ["geometry", "--model", f, "--at",
                       os.path.join(DATA, "elbow_postures.csv"), "--out", o + "/g.csv"]),
        ("optimise-postures", "arm26_postures.json",
         lambda f, o: ["optimise", "--model", os.path.join(ROOT, "models", "opensim", "arm26.osim"),
                       "--postures", f, "--starts", "1", "--t1", "0.2",
                       "--disturbance-duration", "0.05", "--quiet", "--out", o + "/eps.json"]),
        ("reach", "arm26_reach_short.json",
         lambda f, o: ["reach", "--model", os.path.join(ROOT, "models", "opensim", "arm26.osim"),
                       "--protocol", f, "--quiet", "--out", o + "/reach"]),
        ("export-osim", "two_muscle_arm.json",
         lambda f, o: ["export", "osim", "--model", f, "--out", o + "/arm.osim"]),
        ("geometry-osim", "osim",
         lambda f, o: ["geometry", "--model", f, "--at",
                       os.path.join(DATA, "osim", "pendulum_postures.csv"), "--out",
                       o + "/g.csv"]),
    ]
    codes, failures = {}, []
    for i in range(runs):
        name, fixture, args = cases[i % len(cases)]
        box = tempfile.mkdtemp(prefix="hostile_")
        try:
            work, out = os.path.join(box, "work"), os.path.join(box, "work", "out")
            os.makedirs(out)
            if fixture is None:  # a run CSV with one cell replaced
                f = os.path.join(box, "input.csv")
                lines = open(run_csv).read().splitlines()
                row = rng.randrange(len(lines))
                cells = lines[row].split(",")
                cells[rng.randrange(len(cells))] = str(rng.choice(
                    ["nan", "inf", "", "x", "1e999", "-1e308", "0", "1,2", "t"]))
                lines[row] = ",".join(cells)
                with open(f, "w") as out_file:
                    out_file.write("\n".join(lines) + "\n")
            elif fixture == "osim":  # an OpenSim model with one line changed, or cut
                f = os.path.join(box, "input.osim")
                lines = open(os.path.join(DATA, "osim", "pendulum_4x.osim")).read().splitlines()
                k = rng.randrange(len(lines))
                op = rng.randrange(4)
                if op == 0:  # a number replaced
                    lines[k] = re.sub(r"-?\d+(\.\d+)?", lambda m: str(rng.choice(
                        ["nan", "inf", "-1", "1e999", "0", "x", "1e-320", "3 4"])), lines[k],
                        count=1)
                elif op == 1:
                    del lines[k]
                elif op == 2:
                    lines.insert(k, lines[rng.randrange(len(lines))])
                else:
                    lines = lines[:k]
                with open(f, "w") as out_file:
                    out_file.write("\n".join(lines) + "\n")
            else:
                f = os.path.join(box, "input.json")
                write(f, mutate(load(fixture), rng))
            keep = os.environ.get("HOSTILE_KEEP")
            try:
                r = subprocess.run([ehtm] + args(f, out), cwd=work, capture_output=True,
                                   timeout=60)
            except subprocess.TimeoutExpired:
                failures.append(f"{name} #{i}: past 60 s")
                if keep:
                    shutil.copy(f, os.path.join(keep, f"{name}_{i}.json"))
                continue
            codes[r.returncode] = codes.get(r.returncode, 0) + 1
            if r.returncode not in (0, 2, 3):
                failures.append(f"{name} #{i}: exit {r.returncode}: {r.stderr[-300:]!r}")
                if keep:
                    shutil.copy(f, os.path.join(keep, f"{name}_{i}" + os.path.splitext(f)[1]))
            for dirpath, _, files in os.walk(box):
                for fn in files:
                    p = os.path.join(dirpath, fn)
                    if p == f:
                        continue
                    if not p.startswith(out):
                        failures.append(f"{name} #{i}: wrote {p}")
                    elif p.endswith(".csv"):
                        text = open(p, errors="replace").read()
                        cells = [c for line in text.splitlines()[1:] for c in line.split(",")]
                        if any(c.strip().lower() in ("nan", "inf", "-inf") for c in cells):
                            failures.append(f"{name} #{i}: NaN or inf in {p}")
                            if keep:
                                shutil.copy(f, os.path.join(keep, f"{name}_{i}.json"))
        finally:
            shutil.rmtree(box, ignore_errors=True)
    shutil.rmtree(fixtures, ignore_errors=True)
    print("exit codes:", dict(sorted(codes.items())))
    for line in failures:
        print("FAIL", line)
    print(f"{runs - len(failures)} passed, {len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
