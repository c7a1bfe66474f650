"""The tuning page, ``frictionlab app``: Panel controls and Bokeh plots in the browser.

:mod:`frictionlab.app.form` turns the controls' values into a validated scenario (and
its TOML file), without Panel; :mod:`frictionlab.app.page` is the page and its server.
Importing this package needs the ``app`` extra (``pip install "frictionlab[app]"``).
"""

from frictionlab._lazy import imported_names
from frictionlab.app.form import (
    DEFAULTS,
    INTERACTIVE_DT,
    PAPER_DT,
    STEP_CHOICES,
    FormCheck,
    check_form,
    scenario_table,
    scenario_toml,
    trace_csv,
)
from frictionlab.app.page import TuningPage, serve, warm_kernel

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
