#!/usr/bin/env bash
# Configures and builds ehtm-arm into build/ (optimised, with debug info; the
# Simbody targets keep NDEBUG undefined, see CMakeLists.txt). With target
# names (scripts/run_main.sh: ehtm), builds only those and what they need:
# the main job does not wait for the tests and the Python module.
set -euo pipefail
cd "$(dirname "$0")/.."
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" "${targets[@]}" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
# The Python package into Debian's Python, so that `/usr/bin/python3 -c "import
# ehtm"` works from anywhere; without root, PYTHONPATH=build/python does.
if [ $# -eq 0 ] && [ "$(id -u)" -eq 0 ]; then
  cmake --install build --component python >> build.log 2>&1 || { tail -20 build.log; exit 1; }
fi
rm -f build.log
