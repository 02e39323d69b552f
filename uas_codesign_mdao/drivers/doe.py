"""Initial designs: maximin Latin hypercube in the unit cube (SMT)."""

import numpy as np


def maximin_lhs(n, dim, seed):
    """``n`` points in [0, 1]^dim, Latin hypercube with SMT's maximin criterion.

    Parameters
    ----------
    n, dim : int
    seed : int

    Returns
    -------
    ndarray (n, dim)
    """
    from smt.sampling_methods import LHS

    if n < 1 or dim < 1:
        raise ValueError(f"a Latin hypercube needs n >= 1 and dim >= 1; got {n}, {dim}")
    limits = np.array([[0.0, 1.0]] * dim)
    return np.asarray(LHS(xlimits=limits, criterion="maximin", seed=int(seed))(n), dtype=float)
