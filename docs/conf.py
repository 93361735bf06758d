"""Sphinx configuration of the rayleigh-walker documentation (`make docs`: docs/_build/html, warnings as errors).

Pages written by hand are Markdown (MyST). At build time `_ext/rwdocs.py` copies the tutorials (jupytext percent
files of examples/) into tutorials/, where myst-nb executes them, and writes generated/: the derived equations with
their steps (the toolkit's own LaTeX), the claims ledger and the findings (from report.json, RAYLEIGH_WALKER_REPORT
or ../report/report.json), and the CLI reference (each command's --help, from the CLI's own parser). The API
reference is autosummary over every module; the docstrings are plain text (math as typed: |x - x_s|, *p), so
rwdocs renders each as written: its first paragraph as the summary, the rest verbatim.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "_ext"))

from rayleigh_walker import __version__  # noqa: E402

project = "rayleigh-walker"
author = "the rayleigh-walker developers"
release = version = __version__
copyright = "2026, " + author

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",      # MathJax 3 copied into the site: the equations render without a network
    "rwdocs",
]
templates_path = ["_templates"]

# Markdown pages and jupytext percent notebooks (the tutorials), executed at every build
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".py": "myst-nb"}
nb_custom_formats = {".py": ["jupytext.reads", {"fmt": "py:percent"}]}
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_timeout = 600
nb_execution_show_tb = True
nb_merge_streams = True
# SymPy's LaTeX of the larger matrices (the co-rotating characteristic matrix) exceeds MathJax's default 5 KiB buffer
mathjax3_config = {"tex": {"maxBuffer": 200 * 1024}}
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
myst_ref_domains = ["std", "py"]

exclude_patterns = ["_build", "_ext", "_templates", "conf.py", "Thumbs.db", ".DS_Store", "**.ipynb_checkpoints", "jupyter_execute"]
# the model files that tutorials load sit beside them (copied from examples/ by rwdocs), but are not pages
_examples = os.path.join(os.path.dirname(__file__), "..", "examples")
exclude_patterns += [f"tutorials/{n}" for n in sorted(os.listdir(_examples))
                     if n.endswith(".py") and not n.startswith("tutorial_")]

autosummary_generate = True
autosummary_imported_members = False
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "none"
napoleon_google_docstring = False
napoleon_numpy_docstring = True

html_theme = "furo"
html_title = f"rayleigh-walker {release}"
nitpicky = False
suppress_warnings = ["mystnb.unknown_mime_type"]
