#!/usr/bin/env bash
# Writes `ehtm formats` (every input format's field table) into the README's
# "Input formats" section, between its two markers. Run after changing a
# format's table; a test fails while the two differ. Needs the build.
set -euo pipefail
cd "$(dirname "$0")/.."
build/apps/ehtm formats > build/formats.md
/usr/bin/python3 - <<'PY'
begin, end = "<!-- ehtm formats: begin -->\n", "<!-- ehtm formats: end -->\n"
readme = open("README.md").read()
head, rest = readme.split(begin)
_, tail = rest.split(end)
open("README.md", "w").write(head + begin + open("build/formats.md").read() + end + tail)
PY
echo "README.md: Input formats updated"
