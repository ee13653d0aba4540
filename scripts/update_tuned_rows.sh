#!/usr/bin/env bash
# Tunes the rows of experiments/kistemaker2006/tuning_start.json (`ehtm tune`,
# as its `tuning` block says) and writes experiments/kistemaker2006/protocol.json:
# tuning_start.json with the tuned rows, every other field as it is. The
# tuning's tables are in results/tuning/. Needs the build (scripts/build.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
start=experiments/kistemaker2006/tuning_start.json
out=results/tuning
build/apps/ehtm tune --protocol "$start" --out "$out"
/usr/bin/python3 - "$start" "$out/tuned_protocol.json" experiments/kistemaker2006/protocol.json <<'PY'
import collections, json, sys
start, tuned, target = sys.argv[1:]
protocol = json.load(open(start), object_pairs_hook=collections.OrderedDict)
protocol["controllers"] = json.load(open(tuned))["controllers"]
with open(target + ".part", "w") as f:
    json.dump(protocol, f, indent=1)
    f.write("\n")
import os
os.replace(target + ".part", target)
print("wrote", target)
PY
