"""Sphinx configuration of the frictionlab documentation.

Build (the README's command): ``sphinx-build -W --keep-going -b html docs docs/_build/html``.
Every warning fails the build. The gallery (``examples/gallery/plot_*.py``) is executed
while the documentation builds; the API reference is generated from the docstrings.

The pages of ``docs/*.md`` are the single source: they are included as they are (MyST),
so the notes read the same on GitHub and on the site. The table of contents of
``index.md`` is completed here (``_complete_index``): the user guide and theory pages are
shown in the order of ``GUIDE_PAGES`` and ``THEORY_PAGES`` where they exist, and every
other ``docs/*.md`` page appears under "Design notes" without being listed anywhere, so
a page added by a later issue is on the site (and not an orphan that fails ``-W``) with
no edit here.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import frictionlab

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))  # gallery_scrapers

project = "frictionlab"
author = "frictionlab developers"
copyright = "frictionlab developers, MIT licence"
version = release = frictionlab.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_parser",
    "sphinx_gallery.gen_gallery",
    # MathJax copied into the site, so the equations render without a network.
    "sphinx-mathjax-offline",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "**.ipynb_checkpoints", "auto_examples/*.ipynb"]

# Pages shown first, in this order, where they exist; the rest of docs/*.md follows
# under "Design notes" (see the module docstring).
GUIDE_PAGES = ["getting-started", "identification", "sampled-control", "app"]
THEORY_PAGES = ["observer", "stability", "multi-parameter-observer", "analysis"]
_NOT_NOTES = {"index", *GUIDE_PAGES, *THEORY_PAGES}


def _pages(names: list[str]) -> str:
    return "\n".join(name for name in names if (HERE / f"{name}.md").is_file())


def _notes() -> str:
    pages = sorted(p.stem for p in HERE.glob("*.md") if p.stem not in _NOT_NOTES)
    first = [p for p in ("architecture", "paper-notes") if p in pages]
    return "\n".join(first + [p for p in pages if p not in first])


def _complete_index(app, docname: str, source: list[str]) -> None:
    """Fill the ``@GUIDE@``, ``@THEORY@`` and ``@NOTES@`` lists of ``index.md``."""
    if docname != "index":
        return
    source[0] = (
        source[0]
        .replace("@GUIDE@", _pages(GUIDE_PAGES))
        .replace("@THEORY@", _pages(THEORY_PAGES))
        .replace("@NOTES@", _notes())
    )


def _index_outdated(app, env, added, changed, removed) -> list[str]:
    """Re-read ``index.md`` when a page comes or goes (its lists are computed)."""
    return ["index"] if added or removed else []


def setup(app) -> None:
    app.connect("source-read", _complete_index)
    app.connect("env-get-outdated", _index_outdated)


# -- MyST: the docs/*.md pages as they are ----------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "deflist"]
myst_heading_anchors = 3

# -- API reference ------------------------------------------------------------------------
autosummary_generate = True
autosummary_imported_members = True
autodoc_default_options = {
    "members": True,
    "inherited-members": False,
    # pydantic's machinery on every parameter class; the fields are in the docstrings.
    "exclude-members": "model_config, model_fields, model_computed_fields",
}
autodoc_typehints = "none"  # numpydoc's Parameters sections carry the types and units
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False
numpydoc_validation_checks: set[str] = set()

templates_path = ["_templates"]

# -- Gallery: executed at every build ------------------------------------------------------
os.environ.setdefault("MPLBACKEND", "Agg")
sphinx_gallery_conf = {
    "examples_dirs": str(HERE.parent / "examples" / "gallery"),
    "gallery_dirs": "auto_examples",
    "filename_pattern": r"/plot_",
    "ignore_pattern": r"__init__\.py",
    "download_all_examples": False,
    "remove_config_comments": True,
    "abort_on_example_error": True,
    "within_subsection_order": "FileNameSortKey",
    "show_memory": False,
    # The Figures frictionlab.plotting builds without pyplot, then pyplot's figures.
    "image_scrapers": ("gallery_scrapers.unmanaged_matplotlib_figures", "matplotlib"),
    "matplotlib_animations": False,
    "min_reported_time": 1,
}

# -- HTML -----------------------------------------------------------------------------------
html_theme = "pydata_sphinx_theme"
html_title = f"frictionlab {release}"
html_theme_options = {
    "navigation_with_keys": False,
    "show_toc_level": 2,
    "header_links_before_dropdown": 4,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_sidebars = {"**": ["sidebar-nav-bs"]}
html_show_sourcelink = False
