"""Pareto utilities (minimization): non-dominated filtering and hypervolume.

Thin wrappers over pymoo, so that the driver and the tests use one definition.
"""

import numpy as np
from pymoo.indicators.hv import HV
from pymoo.util.nds.non_dominated_sorting import NonDominatedSorting as _NonDominatedSorting


def non_dominated(F):
    """Indices of the non-dominated rows of ``F`` (n, m), duplicates kept once."""
    F = np.atleast_2d(np.asarray(F, dtype=float))
    if F.shape[0] == 0:
        return np.zeros(0, dtype=int)
    _, first = np.unique(F, axis=0, return_index=True)
    first = np.sort(first)
    front = _NonDominatedSorting().do(F[first], only_non_dominated_front=True)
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


def best_subset_hypervolume(P, k, ref_point, start=None, return_chosen=False):
    """Largest hypervolume of ``start`` plus at most ``k`` rows of ``P`` (two objectives).

    Exact hypervolume subset selection by dynamic programming, O(k n^2) time and
    O(n^2) memory for n candidate points: sorted by the first objective, a chosen point
    i adds, up to the next chosen point l, the area between its second objective and
    what ``start`` already dominates there, so the total is a sum over consecutive
    chosen pairs.

    Parameters
    ----------
    P : ndarray (n, 2)
        Candidate points (minimization).
    k : int
        Largest number of points to choose.
    ref_point : ndarray (2,)
    start : ndarray (s, 2), optional
        Points that are in the set anyway (their hypervolume is included).
    return_chosen : bool
        Also return the chosen rows' indices into ``P``.

    Returns
    -------
    float
        ``max over C, |C| <= k, of hypervolume(start + C)``.
    chosen : ndarray of int
        Only with ``return_chosen``: the rows of ``P`` in C (sorted).
    """
    ref = np.asarray(ref_point, dtype=float)
    P = np.atleast_2d(np.asarray(P, dtype=float))
    if ref.size != 2 or P.shape[1] != 2:
        raise ValueError("best_subset_hypervolume: two objectives only "
                         f"(got points of {P.shape[1]}, reference of {ref.size})")
    S = np.zeros((0, 2)) if start is None else np.asarray(start, float).reshape(-1, 2)
    base = hypervolume(S, ref) if len(S) else 0.0
    rows = np.flatnonzero(np.all(P < ref, axis=1))
    if k < 1 or not rows.size:
        return (base, np.zeros(0, int)) if return_chosen else base
    rows = rows[non_dominated(P[rows])]
    rows = rows[np.argsort(P[rows, 0])]
    x, y = P[rows, 0], P[rows, 1]
    # what start dominates: height min(ref2, lowest f2 of start left of x), piecewise
    # constant on [edges_j, edges_j+1)
    S = S[np.all(S < ref, axis=1)]
    S = S[non_dominated(S)] if len(S) else S
    S = S[np.argsort(S[:, 0])]
    edges = np.concatenate([[-np.inf], S[:, 0], [np.inf]])
    heights = np.concatenate([[ref[1]], S[:, 1]])
    upper = np.append(x, ref[0])            # the next chosen point's f1, or ref1 (last)
    # gain[i, l]: area point i adds on [x_i, upper_l) above y_i (l > i; else unused)
    gain = np.zeros((x.size, upper.size))
    for lo_e, hi_e, h in zip(edges[:-1], edges[1:], heights):
        depth = np.clip(h - y, 0.0, None)
        if not np.any(depth):
            continue
        width = np.clip(np.minimum(upper[None, :], hi_e) - np.maximum(x, lo_e)[:, None],
                        0.0, None)
        gain += width * depth[:, None]
    best = gain[:, -1].copy()               # one point: i alone up to ref1
    chain = gain[:, :-1]
    chain[np.tril_indices(x.size)] = -np.inf  # only a later point can follow i
    follow = []                             # per added point: i's successor, -1 = none
    for _ in range(min(k, x.size) - 1):
        # i followed by the best arrangement (of one fewer point) starting at l > i
        total = chain + best[None, :]
        nxt = np.argmax(total, axis=1)
        longer = total[np.arange(x.size), nxt]
        if not np.any(longer > best):
            break                           # more points add nothing
        follow.append(np.where(longer > best, nxt, -1))
        best = np.maximum(best, longer)
    i = int(np.argmax(best))
    value = base + float(best[i])
    if not return_chosen:
        return value
    chosen = [i]
    for nxt in reversed(follow):
        if nxt[i] >= 0:
            i = int(nxt[i])
            chosen.append(i)
    return value, np.sort(rows[chosen])
