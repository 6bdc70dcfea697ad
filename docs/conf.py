"""Sphinx configuration of wheelflat's documentation site.

Built with ``python -m sphinx -W --keep-going -b html docs docs/_build/html`` (the README says so); every warning
is an error. The gallery's scripts (``examples/``) run at every build, the tutorial's commands run as they are
written (``docs/_ext/wheelflat_docs.py``), and the reference tables are made from the registries at every build.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE / "_ext"))

import wheelflat  # noqa: E402

project = "wheelflat"
author = "the wheelflat developers"
copyright = "2026, the wheelflat developers"
release = wheelflat.__version__
version = release

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",  # MathJax copied into the site, so that it reads offline
    "sphinx.ext.intersphinx",
    "numpydoc",
    "sphinx_gallery.gen_gallery",
    "wheelflat_docs",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "_work", "auto_examples/*.ipynb", "auto_examples/*.py", "**.zip"]
# figures the README and the pages share live in docs/ itself; the site's own generated files under _work
suppress_warnings: list[str] = []

# the command line's "--option" stays two hyphens, as a user types it
smartquotes = False

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3

# the API: numpydoc renders the docstrings; autosummary writes a page per documented object
autosummary_generate = True
autodoc_default_options = {"undoc-members": False, "show-inheritance": False}
autodoc_typehints = "none"  # the numpydoc sections carry the types with their units
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

intersphinx_mapping: dict[str, tuple[str, str | None]] = {}  # built offline: no links that need the network

# the gallery: every example runs at each build; one that fails fails the build
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "abort_on_example_error": True,
    "only_warn_on_example_error": False,
    "download_all_examples": False,
    "remove_config_comments": True,
    "within_subsection_order": "FileNameSortKey",
    "min_reported_time": 1,
    "show_memory": False,
    "plot_gallery": "True",
}

html_theme = "pydata_sphinx_theme"
html_title = f"wheelflat {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "footer_start": ["copyright"],
    "footer_end": ["sphinx-version"],
    "secondary_sidebar_items": ["page-toc"],
}
html_static_path: list[str] = []
html_last_updated_fmt = None

# the tutorial's commands run in this folder, left for a reader to look at
os.environ.setdefault("MPLBACKEND", "Agg")
