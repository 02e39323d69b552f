"""OpenMDAO drivers: multi-objective Bayesian optimization.

``MultiObjectiveBayesianDriver`` loads OpenMDAO on first use (PEP 562), so that the
light modules of this package (the ledger, the Pareto tools) can be read without it.
"""

from .._lazy import lazy_exports

_EXPORTS = {"MultiObjectiveBayesianDriver": "mobo_driver"}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
