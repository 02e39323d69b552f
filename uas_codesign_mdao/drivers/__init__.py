"""OpenMDAO drivers: multi-objective Bayesian optimization."""

from .mobo_driver import MultiObjectiveBayesianDriver

__all__ = ["MultiObjectiveBayesianDriver"]
