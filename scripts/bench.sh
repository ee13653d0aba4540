#!/usr/bin/env bash
# Builds ehtm-arm optimised (RelWithDebInfo: -O2; Simbody targets keep
# NDEBUG undefined) and prints the speed tables of apps/ehtm_bench.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/apps/ehtm_bench
PYTHONPATH=build/python /usr/bin/python3 scripts/bench_python.py
