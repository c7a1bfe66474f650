"""Decay rate of the switching error system against dwell time (Remark 2.3), by topic.

* :mod:`~frictionlab.analysis.decay.periodic` — periodic switching, exact closed form.
* :mod:`~frictionlab.analysis.decay.dwell_models` — laws of random dwell times (the
  :class:`DwellDistribution` protocol, uniform, shifted exponential).
* :mod:`~frictionlab.analysis.decay.monte_carlo` — random dwell times, Monte Carlo.
* :mod:`~frictionlab.analysis.decay.lower_bound` — guaranteed rate for dwell ``>= τ``.
* :mod:`~frictionlab.analysis.decay.injection` — the paper's (55) with Lemma 2.1.

All rates are in 1/s, a decay ``‖e(t)‖ ~ e^{−rate·t}``.

References
----------
Paper eqs. (13)–(14), (27)–(32), (35), (46), (51)–(55) and Remark 2.3.
"""

from frictionlab._lazy import imported_names
from frictionlab.analysis.decay.dwell_models import (
    DwellDistribution,
    ShiftedExponentialDwell,
    UniformDwell,
)
from frictionlab.analysis.decay.injection import (
    injected_bound_constant,
    injected_decay_bound,
    injected_periodic_decay_rate,
    injection_gains,
)
from frictionlab.analysis.decay.lower_bound import dwell_time_decay_lower_bound
from frictionlab.analysis.decay.monte_carlo import (
    RandomDwellDecay,
    random_dwell_decay_rate,
    required_burn_in,
    smallest_mean_dwell,
)
from frictionlab.analysis.decay.periodic import periodic_decay_rate

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
