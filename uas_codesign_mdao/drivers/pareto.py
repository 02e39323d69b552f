"""Pareto utilities (minimization): non-dominated filtering and hypervolume.

Thin wrappers over pymoo, so that the driver and the tests use one definition.
"""

import numpy as np
from pymoo.indicators.hv import HV
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting


def non_dominated(F):
    """Indices of the non-dominated rows of ``F`` (n, m), duplicates kept once."""
    F = np.atleast_2d(np.asarray(F, dtype=float))
    if F.shape[0] == 0:
        return np.zeros(0, dtype=int)
    _, first = np.unique(F, axis=0, return_index=True)
    first = np.sort(first)
    front = NonDominatedSorting().do(F[first], only_non_dominated_front=True)
    return np.sort(first[front])


def hypervolume(F, ref_point):
    """Hypervolume dominated by ``F`` and bounded by ``ref_point`` (pymoo's HV)."""
    F = np.atleast_2d(np.asarray(F, dtype=float))
    ref = np.asarray(ref_point, dtype=float)
    F = F[np.all(F < ref, axis=1)] if F.size else F
    if F.shape[0] == 0:
        return 0.0
    return float(HV(ref_point=ref)(F))


def box_decomposition(front, ref_point):
    """Boxes [lower, upper) that partition the region the front does not dominate.

    The region is ``{y <= ref, y not dominated by front}`` (minimization). On the grid
    of the front's coordinates in the first m - 1 objectives, each cell is one box,
    open downwards in the last objective up to the lowest front value that dominates
    the cell's lower corner (or the reference); neighbouring cells along the last grid
    axis with the same top are merged. Exact for any number of objectives; n + 1 boxes
    for two, at most (n + 1)^(m - 1) in general.

    Parameters
    ----------
    front : ndarray (n, m)
        Non-dominated points (others are harmless but make more boxes).
    ref_point : ndarray (m,)

    Returns
    -------
    lower, upper : ndarray (k, m)
        Box corners; ``-inf`` where a box is open.
    """
    ref = np.asarray(ref_point, dtype=float)
    m = ref.size
    P = np.atleast_2d(np.asarray(front, dtype=float)).reshape(-1, m)
    P = P[np.all(P < ref, axis=1)]
    grids = [np.concatenate([[-np.inf], np.unique(P[:, j]), [ref[j]]]) for j in range(m - 1)]
    mesh = np.meshgrid(*[g[:-1] for g in grids], indexing="ij")
    shape = mesh[0].shape
    lo = np.stack([g.ravel() for g in mesh], axis=1)                    # cell lower corners
    mesh_hi = np.meshgrid(*[g[1:] for g in grids], indexing="ij")
    hi = np.stack([g.ravel() for g in mesh_hi], axis=1)
    if P.shape[0]:
        # front points dominating the cell's lower corner in the first m - 1 objectives
        dom = np.all(P[None, :, :m - 1] <= lo[:, None, :], axis=2)
        top = np.where(dom, P[None, :, m - 1], np.inf).min(axis=1)
    else:
        top = np.full(lo.shape[0], np.inf)
    top = np.minimum(top, ref[m - 1])
    if m > 2:
        # neighbouring cells along the last grid axis with the same top are one box
        # (same integral, fewer terms: 3721 -> 671 boxes for 60 points on a sphere)
        top_grid = top.reshape(shape)
        first = np.ones(shape, bool)
        first[..., 1:] = top_grid[..., 1:] != top_grid[..., :-1]
        starts = np.flatnonzero(first.ravel())
        # each run ends where the next starts, or at its row's end
        run_id = np.cumsum(first.ravel()) - 1
        ends = np.zeros(starts.size, int)
        np.maximum.at(ends, run_id, np.arange(run_id.size))
        lo, top = lo[starts], top[starts]
        hi = np.column_stack([hi[starts, :m - 2], hi[ends, m - 2]])
    keep = top > -np.inf
    lower = np.column_stack([lo, np.full(lo.shape[0], -np.inf)])[keep]
    upper = np.column_stack([hi, top])[keep]
    return lower, upper
