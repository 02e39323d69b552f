"""Derivative checks for your own components and models, as this package checks its own.

:func:`check_partials` compares every sub-Jacobian a component gives (analytic, complex
step or its own finite differences) with an independent central difference, and fails
naming every pair that disagrees: a declared partial that ``compute_partials`` never
fills (silently zero) fails like a wrong one. :func:`check_totals` does the same for a
model's total derivatives, every entry of every pair (not only the first mismatch). A
step that fails inside either (a design past its bound) leaves the model as it was
(:func:`~uas_codesign_mdao.api.restoring_failed_steps`).
"""

import numpy as np
from openmdao.utils.assert_utils import assert_check_partials

from .._om_compat import restoring_failed_steps

__all__ = ["check_partials", "check_totals"]


def _reference(method, form, step):
    """The difference scheme's keywords: ``form`` for 'fd' only, ``step`` when given."""
    return {**({"form": form} if method == "fd" else {}),
            **({} if step is None else {"step": step})}


def check_partials(prob, includes=None, *, method="fd", form="central", step=None,
                   atol=1e-6, rtol=1e-5, **options):
    """Check a problem's component partials against independent differences.

    Parameters
    ----------
    prob : om.Problem
        Set up (``force_alloc_complex=True`` if a component uses complex step).
    includes : str or list of str, optional
        Glob patterns of the components to check (OpenMDAO's ``includes``); default all.
    method, form, step : str, str, float
        The reference: by default central finite differences; ``step`` None is
        OpenMDAO's default for the method (1e-6 for 'fd', 1e-40 for 'cs'); ``form`` is
        used by 'fd' only.
    atol, rtol : float
        Allowed absolute and relative difference per sub-Jacobian.
    **options
        More of ``Problem.check_partials``' keywords (e.g. ``step_calc="rel_element"``).

    Returns
    -------
    dict
        ``Problem.check_partials``' data.

    Raises
    ------
    AssertionError
        Naming every component, output, input and the differences that exceed the
        tolerances (OpenMDAO's ``assert_check_partials``).
    """
    prob.run_model()
    options.update(_reference(method, form, step))
    with restoring_failed_steps():
        data = prob.check_partials(method=method, includes=includes, out_stream=None,
                                   **options)
    try:
        assert_check_partials(data, atol=atol, rtol=rtol)
    except (ValueError, AssertionError) as exc:  # OpenMDAO 3.45 raises ValueError
        raise AssertionError(str(exc)) from None
    return data


def check_totals(prob, of=None, wrt=None, *, method="fd", form="central", step=None,
                 atol=1e-6, rtol=1e-5, **options):
    """Check a model's total derivatives against differences of the whole model.

    Parameters
    ----------
    prob : om.Problem
    of, wrt : list of str, optional
        Responses and design variables (default the driver's).
    method, form, step, atol, rtol, **options
        As :func:`check_partials` (``Problem.check_totals``' keywords).

    Returns
    -------
    dict
        ``Problem.check_totals``' data.

    Raises
    ------
    AssertionError
        Listing every (of, wrt) pair whose derivative differs, with its largest
        absolute and relative difference.
    """
    prob.run_model()
    options.update(_reference(method, form, step))
    with restoring_failed_steps():
        data = prob.check_totals(of=of, wrt=wrt, method=method, out_stream=None, **options)
    if not data:
        raise AssertionError("check_totals found no derivative to check (no design "
                             "variables or responses?)")
    bad = []
    for key, entry in data.items():
        computed, reference = np.asarray(entry["J_fwd"]), np.asarray(entry["J_fd"])
        error = np.abs(computed - reference)
        if np.any(error > atol + rtol * np.abs(reference)):
            rel = np.max(error / np.maximum(np.abs(reference), 1e-300))
            bad.append(f"{key}: largest difference {np.max(error):.3g} (relative {rel:.3g})")
    if bad:
        raise AssertionError("total derivatives differ from the differences:\n  "
                             + "\n  ".join(bad))
    return data
