"""Sphinx configuration of the heliswim user guide (built by scripts/docs).

The guide is MyST Markdown; tutorials are MyST notebooks executed at build
time by myst-nb with the installed heliswim package, so their outputs and
figures are real. The config, CLI and JSON references are generated at build
time from the code (see _ext/heliswim_reference.py).
"""

import os
import sys

sys.path.insert(0, os.path.abspath("_ext"))

project = "heliswim"
author = "the heliswim developers"
copyright = "2026, the heliswim developers"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "heliswim_reference",
]

myst_enable_extensions = ["dollarmath", "colon_fence", "deflist"]
myst_heading_anchors = 3
# Execute every notebook on each build (no cache: the outputs are the code's).
nb_execution_mode = "force"
# A hang fails the build; a slow machine does not: a validation cell hit the
# former 180 s limit with tests running beside the build (issue #47).
nb_execution_timeout = 600
nb_execution_raise_on_error = True
nb_execution_show_tb = True

exclude_patterns = ["_build", "_generated", "requirements.txt", "numerics/benchmarks-table.md", "**.ipynb_checkpoints"]
html_theme = "furo"
html_title = "heliswim"
html_static_path = []
autodoc_member_order = "bysource"
napoleon_numpy_docstring = True
# Keep `--flag` and "quotes" as typed (CLI flags in docstrings and tables).
smartquotes = False


def _print_notebook_times(app, exception):
    """Each executed page's runtime, slowest first: where the build's time goes."""
    if exception is not None:
        return
    from myst_nb.sphinx_ import NbMetadataCollector

    times = []
    for docname in app.env.found_docs:
        data = NbMetadataCollector.get_exec_data(app.env, docname)
        if data and data.get("runtime") is not None:
            times.append((data["runtime"], docname))
    times.sort(reverse=True)
    total = sum(t for t, _ in times)
    print(f"notebooks executed: {len(times)} in {total:.0f} s")
    for runtime, docname in times:
        print(f"  {runtime:6.1f} s  {docname}")


def setup(app):
    app.connect("build-finished", _print_notebook_times)
