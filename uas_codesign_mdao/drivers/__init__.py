"""OpenMDAO drivers: multi-objective Bayesian optimization.

``MultiObjectiveBayesianDriver`` loads OpenMDAO on first use (PEP 562), so that the
light modules of this package (the ask/tell core, the ledger, the Pareto tools) can be
used without it: ``BayesianOptimizer`` and its settings are the algorithm with no
OpenMDAO import (:mod:`.core`).
"""

from .._lazy import lazy_exports

_EXPORTS = {"MultiObjectiveBayesianDriver": "mobo_driver", "BayesianOptimizer": "core",
            "MOBOSettings": "core", "SurrogateSettings": "core",
            "AcquisitionSettings": "core", "FrontSettings": "core"}
__all__ = sorted(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)
