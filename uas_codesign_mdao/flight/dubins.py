"""Dubins paths in plan: shortest curves of bounded curvature through ordered waypoints.

Pure numpy. A Dubins path joins two planar configurations (position, heading) by at
most three pieces, each a left turn (L), a straight (S) or a right turn (R) at one
radius; the shortest is one of LSL, RSR, LSR, RSL, RLR, LRL (Dubins 1957, in the
normalized form of Shkel and Lumelsky 2001). :func:`route` chains them through a
mission's waypoints with the heading at every waypoint chosen by dynamic programming
over a heading grid: the shortest such chain, the plan of the trajectory NLP's
envelope start (:meth:`~.guesses.InitialGuesses.envelope_guess`).
"""

from dataclasses import dataclass

import numpy as np

__all__ = ["DubinsRoute", "dubins_lengths", "route"]

WORDS = ("LSL", "RSR", "LSR", "RSL", "RLR", "LRL")
_TURN = {"L": 1.0, "S": 0.0, "R": -1.0}
TWO_PI = 2.0 * np.pi


def _mod(x):
    return np.mod(x, TWO_PI)


def _words(d, a, b):
    """Normalized piece lengths (t, p, q) of the six words, (6, 3, ...); nan if none."""
    sa, sb, ca, cb = np.sin(a), np.sin(b), np.cos(a), np.cos(b)
    cab = np.cos(a - b)
    nan = np.full(np.broadcast(d, a, b).shape, np.nan)
    out = np.empty((6, 3) + nan.shape)
    with np.errstate(invalid="ignore"):
        # LSL
        p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sa - sb)
        th = np.arctan2(cb - ca, d + sa - sb)
        out[0] = [np.where(p2 >= 0, _mod(th - a), nan), np.sqrt(p2), _mod(b - th)]
        # RSR
        p2 = 2.0 + d * d - 2.0 * cab + 2.0 * d * (sb - sa)
        th = np.arctan2(ca - cb, d - sa + sb)
        out[1] = [np.where(p2 >= 0, _mod(a - th), nan), np.sqrt(p2), _mod(th - b)]
        # LSR
        p2 = -2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb)
        p = np.sqrt(p2)
        th = np.arctan2(-ca - cb, d + sa + sb) - np.arctan2(-2.0, p)
        out[2] = [np.where(p2 >= 0, _mod(th - a), nan), p, _mod(th - b)]
        # RSL
        p2 = -2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb)
        p = np.sqrt(p2)
        th = np.arctan2(ca + cb, d - sa - sb) - np.arctan2(2.0, p)
        out[3] = [np.where(p2 >= 0, _mod(a - th), nan), p, _mod(b - th)]
        # RLR
        c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0
        p = _mod(TWO_PI - np.arccos(c))
        t = _mod(a - np.arctan2(ca - cb, d - sa + sb) + p / 2.0)
        out[4] = [np.where(np.abs(c) <= 1, t, nan), p, _mod(a - b - t + p)]
        # LRL
        c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0
        p = _mod(TWO_PI - np.arccos(c))
        t = _mod(-a - np.arctan2(ca - cb, d + sa - sb) + p / 2.0)
        out[5] = [np.where(np.abs(c) <= 1, t, nan), p, _mod(b - a - t + p)]
    bad = np.isnan(out[:, 0])
    out[:, 1][bad] = np.nan
    out[:, 2][bad] = np.nan
    return out


def _normalized(start, end, heading0, heading1, radius):
    delta = np.asarray(end, float)[..., :2] - np.asarray(start, float)[..., :2]
    theta = np.arctan2(delta[..., 1], delta[..., 0])
    d = np.hypot(delta[..., 0], delta[..., 1]) / radius
    return d, _mod(np.asarray(heading0) - theta), _mod(np.asarray(heading1) - theta)


def dubins_lengths(start, end, heading0, heading1, radius):
    """Length [m] of the shortest Dubins path and its word, broadcast over headings.

    Parameters
    ----------
    start, end : array_like (2,)
        Planar positions [m].
    heading0, heading1 : array_like
        Headings [rad] at start and end (broadcast together).
    radius : float
        Turn radius [m] (> 0).

    Returns
    -------
    (ndarray, ndarray)
        Lengths [m] and the index into :data:`WORDS` of the shortest word.
    """
    d, a, b = _normalized(start, end, heading0, heading1, radius)
    pieces = _words(d, a, b)
    total = np.sum(pieces, axis=1)  # (6, ...)
    total = np.where(np.isnan(total), np.inf, total)
    word = np.argmin(total, axis=0)
    return np.min(total, axis=0) * radius, word


def _pieces(start, end, heading0, heading1, radius):
    """The shortest path's pieces: list of (turn sign, length [m])."""
    d, a, b = _normalized(start, end, heading0, heading1, radius)
    pieces = _words(d, a, b)
    total = np.sum(pieces, axis=1)
    w = int(np.nanargmin(total))
    return [(_TURN[c], float(pieces[w, i]) * radius) for i, c in enumerate(WORDS[w])]


@dataclass
class DubinsRoute:
    """A planar Dubins chain through ordered waypoints.

    Attributes
    ----------
    radius : float
        Turn radius [m].
    headings : ndarray (n,)
        Heading [rad] at each waypoint.
    leg_lengths : ndarray (n - 1,)
        Length [m] of the path between consecutive waypoints.
    pieces : list of list of (float, float)
        Per leg, its pieces as (turn sign: +1 left, 0 straight, -1 right; length [m]).
    start : ndarray (2,)
        The first waypoint in plan.
    """

    radius: float
    headings: np.ndarray
    leg_lengths: np.ndarray
    pieces: list
    start: np.ndarray

    @property
    def length(self):
        """Total length in plan [m]."""
        return float(np.sum(self.leg_lengths))

    def sample(self, s):
        """Plan position (n, 2) [m], heading [rad] and curvature [1/m] at arc lengths s."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, self.length)
        # piece table: start arc length, start position, heading, curvature
        starts, xy, psi, kappa = [], [], [], []
        pos, head, at = np.array(self.start, float), float(self.headings[0]), 0.0
        for leg, h_leg in zip(self.pieces, self.headings):
            head = float(h_leg)  # the leg starts on its waypoint's heading
            for sign, length in leg:
                starts.append(at)
                xy.append(pos.copy())
                psi.append(head)
                kappa.append(sign / self.radius)
                pos, head = _advance(pos, head, sign / self.radius, length)
                at += length
        starts, xy, psi, kappa = (np.array(v) for v in (starts, xy, psi, kappa))
        i = np.clip(np.searchsorted(starts, s, side="right") - 1, 0, len(starts) - 1)
        p, h = _advance(xy[i], psi[i], kappa[i], s - starts[i])
        return p, h, kappa[i]


def _advance(pos, head, kappa, length):
    """Position and heading after ``length`` on a piece of curvature ``kappa``."""
    pos, head = np.asarray(pos, float), np.asarray(head, float)
    kappa, length = np.asarray(kappa, float), np.asarray(length, float)
    turn = kappa * length
    straight = np.abs(kappa) < 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        dx = np.where(straight, length * np.cos(head),
                      (np.sin(head + turn) - np.sin(head)) / np.where(straight, 1.0, kappa))
        dy = np.where(straight, length * np.sin(head),
                      (np.cos(head) - np.cos(head + turn)) / np.where(straight, 1.0, kappa))
    return pos + np.stack([dx, dy], axis=-1), head + turn


def route(waypoints, radius, num_headings=36, end_headings=None):
    """The shortest Dubins chain through ordered plan waypoints, headings on a grid.

    Dynamic programming over ``num_headings`` headings per waypoint (exact for the
    grid; the chain is at most one grid step's worth longer than the continuous
    optimum). Consecutive waypoints closer than 1e-6 m in plan are not allowed.

    Parameters
    ----------
    waypoints : array_like (n, 2 or 3)
        Positions [m]; only x, y are used.
    radius : float
        Turn radius [m].
    num_headings : int
        Heading grid size per waypoint.
    end_headings : sequence of (float or None), optional
        Fixed headings [rad] of the first and last waypoint (None: free).

    Returns
    -------
    DubinsRoute
    """
    w = np.asarray(waypoints, dtype=float)[:, :2]
    n = len(w)
    grid = np.arange(num_headings) * TWO_PI / num_headings
    cand = [grid] * n
    if end_headings is not None:
        for i, h in ((0, end_headings[0]), (n - 1, end_headings[1])):
            if h is not None:
                cand[i] = np.array([float(h)])
    cost = np.zeros(len(cand[0]))
    back = []
    for i in range(n - 1):
        L, _ = dubins_lengths(w[i], w[i + 1], cand[i][:, None], cand[i + 1][None, :], radius)
        total = cost[:, None] + L
        back.append(np.argmin(total, axis=0))
        cost = np.min(total, axis=0)
    j = [int(np.argmin(cost))]
    for bp in reversed(back):
        j.append(int(bp[j[-1]]))
    j.reverse()
    headings = np.array([cand[i][j[i]] for i in range(n)])
    pieces = [_pieces(w[i], w[i + 1], headings[i], headings[i + 1], radius)
              for i in range(n - 1)]
    legs = np.array([sum(length for _, length in leg) for leg in pieces])
    return DubinsRoute(float(radius), headings, legs, pieces, w[0].copy())
