"""Sphinx configuration: the Markdown pages through myst-parser, the API from the numpydoc docstrings.

Build (from the repository root, with the ``docs`` extra installed)::

    python -m sphinx -W --keep-going -b html docs docs/_build/html
"""

from __future__ import annotations

import simulator

project = "bogie-hunting"
author = "bogie-hunting contributors"
release = version = simulator.__version__

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "numpydoc",
]

source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build"]

# Markdown: the pages are written for GitHub. Headings get GitHub-style anchors so that the pages'
# in-page links (file-format.md#...) resolve; $...$ and $$...$$ are math.
myst_heading_anchors = 4
myst_enable_extensions = ["dollarmath"]

# autodoc: defaults as written in the source (``band_hz=DEFAULT_BAND_HZ``, ``speeds_km_h=MC_SPEEDS_KM_H``), never their repr: a
# default array would otherwise be printed element by element in the signature.
autodoc_preserve_defaults = True
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
# No show-inheritance: it writes "Bases: object" under nearly every class, for the few real bases
# (TrackPSD, Protocol, InputError) it would name.
autodoc_default_options = {"members": True}

# numpydoc: no autosummary tables of methods (the members are documented in full below the class),
# no cross-reference links made from the type text ("ndarray, shape (n, 6)" is prose).
numpydoc_show_class_members = False
numpydoc_xref_param_type = False

html_theme = "alabaster"
html_title = f"bogie-hunting {release}"

# autodoc writes a module constant's value into its heading (``FIG3_KX_N_M = array([1.0e6, ...])``,
# the scenario SCHEMA, the OUTPUTS table). A value longer than this is dropped from the heading (the
# constant's doc comment says what it holds); short ones (``BLOCK_REALISATIONS = 128``) stay. A path
# (``plotting.STYLE``) is dropped too: its value is where the build machine keeps the package.
MAX_VALUE_CHARS = 60


def _drop_long_values(app, doctree):
    from sphinx import addnodes

    for sig in doctree.findall(addnodes.desc_signature):
        if sig.parent.get("domain") != "py" or sig.parent.get("objtype") not in ("data", "attribute"):
            continue
        for ann in list(sig.findall(addnodes.desc_annotation)):
            text = ann.astext().strip()
            if text.startswith("=") and (len(text) > MAX_VALUE_CHARS + 2 or "Path(" in text):
                ann.parent.remove(ann)


def setup(app):
    app.connect("doctree-read", _drop_long_values)
    return {"parallel_read_safe": True}
