"""Every use of SMT's private API, in one place (SMT 2.x).

* :func:`smt_options`: SMT renamed ``random_state`` to ``seed``; the options this
  version declares (read from its private option dictionary).
* :func:`krg_class`: SMT's ``KRG`` whose likelihood multistart runs only a part of its
  starts (``starts = (part, parts)``), by overriding SMT's private
  ``_create_optimizer``: the starts of one surrogate's fit can then run in separate
  processes, and the best part is the whole multistart's result, bitwise.
* :func:`splits_starts`: whether this SMT has that hook (before 2.15 it does not).
"""

import numpy as np


def smt_options(cls, options):
    """``options`` that SMT's ``cls`` declares (``random_state`` as ``seed`` if renamed)."""
    declared = set(cls().options._dict)
    if "random_state" not in declared and "seed" in declared:
        options["seed"] = options.pop("random_state")
    return {k: v for k, v in options.items() if k in declared}


class NoValidStart(Exception):
    """A part of the likelihood starts found no finite likelihood."""


def splits_starts():
    """True when this SMT's KRG has the ``_create_optimizer`` hook krg_class needs."""
    from smt.surrogate_models import KRG

    return hasattr(KRG, "_create_optimizer")


_KRG = None


def krg_class():
    """SMT's KRG whose likelihood optimizer can run a part of the starts."""
    global _KRG  # built once: SMT is imported only when a surrogate is fitted
    if _KRG is not None:
        return _KRG
    from smt.surrogate_models import KRG

    class _Part:
        """Run the starts ``part::parts`` of SMT's optimizer; note the first best."""

        def __init__(self, base, model, part, parts):
            self.base, self.model, self.part, self.parts = base, model, part, parts

        def optimize(self, objective, theta_starts, *args, **kwargs):
            mine = np.arange(len(theta_starts))[self.part::self.parts]
            best, first = {"fun": np.inf}, None
            for k in mine:  # the base optimizer's multistart, one start at a time
                result = self.base.optimize(objective, theta_starts[k:k + 1], *args, **kwargs)
                if result is not None and result.get("fun", np.inf) < best["fun"]:
                    best, first = result, int(k)
            if "x" not in best:
                raise NoValidStart()
            self.model.first_best = first
            return best

    class _Parts(KRG):
        starts = (0, 1)

        def _create_optimizer(self):
            base = super()._create_optimizer()
            part, parts = self.starts
            return base if parts == 1 else _Part(base, self, part, parts)

    _KRG = _Parts
    return _KRG
