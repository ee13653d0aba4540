# Sphinx configuration of the ehtm-arm documentation (Debian's python3-sphinx,
# python3-myst-parser for the Markdown pages, autodoc and numpydoc for the
# Python API). Built by the test command with warnings as errors:
#   /usr/bin/python3 -m sphinx -W --keep-going -n -b html docs build/docs
# (PYTHONPATH=build/python, for the API page's `import ehtm`).

project = "ehtm-arm"
author = "the ehtm-arm developers"
copyright = "2026, the ehtm-arm developers"

extensions = ["myst_parser", "sphinx.ext.autodoc", "numpydoc"]
source_suffix = {".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]

# Headings up to ### get anchors, so pages link to each other's sections
# (file.md#section); a link to a missing page or anchor is a warning.
myst_heading_anchors = 3
myst_enable_extensions = ["dollarmath"]

numpydoc_show_class_members = False
autodoc_member_order = "bysource"

html_theme = "furo"
html_title = "ehtm-arm"
