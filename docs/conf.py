"""Sphinx configuration: the docs/ pages (Markdown, through MyST) and the API reference
rendered from the numpydoc docstrings. ``make docs`` builds it warning-free (-W)."""

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # document this checkout, not an installed copy

from compare.citation import version as _version  # noqa: E402

project = "hertzshock"
author = "hertzshock developers"
copyright = "2026, hertzshock developers"
release = _version()

extensions = [
    "myst_parser",
    "numpydoc",
    "sphinx.ext.autodoc",
    "sphinx.ext.mathjax",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "figures", "examples"]

# numpydoc renders the sections; autodoc only lists what a module's __all__ exports
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
autodoc_default_options = {"members": True, "no-value": True}
autodoc_member_order = "bysource"
autodoc_typehints = "none"
autodoc_mock_imports = []

myst_enable_extensions = ["dollarmath"]
myst_heading_anchors = 3
# the pages link to repository files outside docs/ (benchmarks, the example scripts)
suppress_warnings = ["myst.xref_missing"]

html_theme = "alabaster"
html_static_path: list[str] = []
html_theme_options = {"description": "generalized Hertzian chains against their "
                                     "quasi-continuum"}
