# SPDX-License-Identifier: BSD-3-Clause
# Sphinx configuration of the Python reference: autodoc reads the
# docstrings of the installed epipolar package (.ci/docs.sh builds it with
# -W, warnings are errors).
project = "libepipolar (Python)"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon"]
autodoc_member_order = "bysource"
autodoc_typehints = "description"
napoleon_google_docstring = True
napoleon_numpy_docstring = False
napoleon_use_ivar = True  # the Attributes sections as fields: the typed properties are the objects
html_theme = "alabaster"
exclude_patterns = ["_build"]
nitpicky = False
