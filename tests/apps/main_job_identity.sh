#!/usr/bin/env bash
# The main job's table and time series, bit for bit, against a reference run
# (tests/data/main_job.sha256). Usage: main_job_identity.sh EHTM_BINARY SOURCE_DIR
set -euo pipefail
ehtm="$1"
src="$2"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$ehtm" kistemaker --quiet --out "$out" --protocol "$src/experiments/kistemaker2006/protocol.json" \
  --source-model "$src/models/viva_female_arm.json" \
  --target-model "$src/models/thums_v3_male_arm.json" > /dev/null
cd "$out"
grep -v '^#' "$src/tests/data/main_job.sha256" | sha256sum --check --quiet
echo "main job: $(grep -vc '^#' "$src/tests/data/main_job.sha256") files bit-identical to the reference run"
