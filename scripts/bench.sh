#!/usr/bin/env bash
# Builds ehtm-arm optimised (RelWithDebInfo: -O2; Simbody targets keep
# NDEBUG undefined) and prints the speed tables of apps/ehtm_bench.
set -euo pipefail
cd "$(dirname "$0")/.."
# pagmo: the CMA-ES the tuner's algorithm is measured against; MuJoCo: the
# peer simulator on the same elbow (only here: the product needs neither).
scripts/setup.sh libpagmo-dev libmujoco-dev
scripts/build.sh
build/apps/ehtm_bench
build/apps/ehtm_bench_mujoco
build/apps/ehtm_bench_tuning 300
PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py
PYTHONPATH=build/python /usr/bin/python3 scripts/bench_study.py
