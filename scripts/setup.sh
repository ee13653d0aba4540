#!/usr/bin/env bash
# Installs what ehtm-arm needs from Debian 12's packages (run as root, or with
# sudo available). Does nothing when everything is already there. Arguments
# are further packages (scripts/bench.sh: the benchmarks' peers).
set -euo pipefail

packages=(
  cmake g++ make
  libsimbody-dev        # Simbody 3.7: multibody dynamics, integrators
  libeigen3-dev         # linear algebra
  libnlopt-cxx-dev      # optimisation
  libgtest-dev          # tests
  libcli11-dev          # command line
  nlohmann-json3-dev    # model and result files
  libboost-dev          # Boost.Math root finders (header only)
  python3 python3-matplotlib  # plots (scripts/plot_*.py)
  python3-dev pybind11-dev python3-pybind11  # the Python package (python/)
  python3-numpy python3-pytest python3-pandas  # its arrays, tests, DataFrames
  python3-distributed python3-dask python3-tqdm  # parameter studies (ehtm.study)
  python3-openturns python3-scipy  # their samples and Sobol indices
  openssl  # the study's TLS test makes its own certificates
  python3-plotly esbuild  # report pages: plotly.js, minified at build time
  chromium python3-websocket python3-pil  # the pages' test in a headless browser
  python3-sphinx python3-myst-parser python3-numpydoc furo  # the documentation (docs/)
  "$@"
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing ${missing[*]}" >&2
as_root=()
if [ "$(id -u)" -ne 0 ]; then as_root=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
