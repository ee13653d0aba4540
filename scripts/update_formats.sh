#!/usr/bin/env bash
# Writes `ehtm formats` (every input format's field table) into the README's
# "Input formats" section, and `ehtm-study format` into its "Study file"
# section, each between its two markers. Run after changing a
# format's table; a test fails while the two differ. Needs the build.
set -euo pipefail
cd "$(dirname "$0")/.."
build/apps/ehtm formats > build/formats.md
PYTHONPATH=build/python /usr/bin/python3 -m ehtm.study format > build/study_format.md
/usr/bin/python3 - <<'PY'
readme = open("README.md").read()
for marker, source in (("ehtm formats", "build/formats.md"),
                       ("ehtm-study format", "build/study_format.md")):
    begin, end = f"<!-- {marker}: begin -->\n", f"<!-- {marker}: end -->\n"
    head, rest = readme.split(begin)
    _, tail = rest.split(end)
    readme = head + begin + open(source).read() + end + tail
open("README.md", "w").write(readme)
PY
echo "README.md: Input formats and the study file format updated"
