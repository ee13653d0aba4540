#!/usr/bin/env bash
# The README's main command: set up, build, and run the main job.
# For now the main job is a single-muscle isometric contraction of the biceps
# long head (paper Table 5) on its bundled parameter file.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
mkdir -p results
build/apps/ehtm muscle --params models/muscles/viva_bilh.json --lmtu 0.31 --duration 1.5 \
  --stim "0:0,0.1:0,0.1:1,1.1:1,1.1:0,1.5:0" --out results/muscle_isometric.csv
python3 - <<'PY'
import csv
rows = list(csv.DictReader(open("results/muscle_isometric.csv")))
peak = max(rows, key=lambda r: float(r["F_MTU"]))
print("isometric contraction, l_MTU = 0.31 m, STIM 1 from 0.1 s to 1.1 s:")
for t in ("0", "0.1", "0.2", "0.5", "1.1", "1.2", "1.5"):
    r = next(r for r in rows if abs(float(r["t"]) - float(t)) < 1e-9)
    print(f"  t = {float(t):4.2f} s   q = {float(r['q']):.3f}   l_CE = {1000*float(r['l_CE']):7.3f} mm"
          f"   F_MTU = {float(r['F_MTU']):7.2f} N")
print(f"  peak F_MTU = {float(peak['F_MTU']):.2f} N at t = {float(peak['t']):.3f} s"
      f" (results/muscle_isometric.csv)")
PY
