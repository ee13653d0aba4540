#!/usr/bin/env bash
# The README's main command: set up, build, and run the Kistemaker (2006)
# study end to end on the bundled arms (optimise the female arm's equilibria,
# transfer them to the male arm, simulate alpha, lambda and both hybrids
# (the paper's rows, then the tuned and intermittent rows of the protocol),
# score them against the reference), plot it and print the table.
# Results: results/kistemaker/. A second run reuses the equilibrium files
# there; pass --reoptimise to redo them (extra arguments go to ehtm kistemaker).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh ehtm  # the program alone: the tests and Python build with scripts/test.sh
mkdir -p results
build/apps/ehtm kistemaker --out results/kistemaker "$@"
/usr/bin/python3 scripts/plot_kistemaker.py results/kistemaker
