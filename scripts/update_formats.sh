#!/usr/bin/env bash
# Writes `ehtm formats` (every input format's field table) into
# docs/formats.md, and `ehtm-study format` into docs/studies.md's "Study file"
# section, each between its two markers. Run after changing a
# format's table; a test fails while the two differ. Needs the build.
set -euo pipefail
cd "$(dirname "$0")/.."
build/apps/ehtm formats > build/formats.md
PYTHONPATH=build/python /usr/bin/python3 -m ehtm.study format > build/study_format.md
/usr/bin/python3 - <<'PY'
for page, marker, source in (("docs/formats.md", "ehtm formats", "build/formats.md"),
                             ("docs/studies.md", "ehtm-study format", "build/study_format.md")):
    text = open(page).read()
    begin, end = f"<!-- {marker}: begin -->\n", f"<!-- {marker}: end -->\n"
    head, rest = text.split(begin)
    _, tail = rest.split(end)
    open(page, "w").write(head + begin + open(source).read() + end + tail)
PY
echo "docs/formats.md and docs/studies.md: the formats updated"
