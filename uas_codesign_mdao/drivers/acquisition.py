"""Acquisition functions for multi-objective Bayesian optimization (minimization).

Exact expected hypervolume improvement for independent Gaussian predictions, for
any number of objectives, on a box decomposition of the non-dominated region
(:func:`.pareto.box_decomposition`): with ``G(a) = E[(a - y)^+] = s h((a - mu) / s)``,
``h(z) = z Phi(z) + phi(z)``, the improvement inside box k is the product over the
objectives of ``G(u_kj) - G(l_kj)``, so

    EHVI = sum_k prod_j [G(u_kj) - G(l_kj)].

For two objectives the boxes are the n + 1 slabs between the sorted front points and
this is the closed form of ``docs/modelling.md`` section 8. Everything is
vectorized over a population of candidates and computed in log space (``h`` by
``erfcx`` and its asymptotic series), so a genetic algorithm still sees a slope where
EHVI underflows to zero. Constraints enter as the log probability of feasibility.
"""

import numpy as np
from scipy.special import erfcx, log_ndtr, logsumexp

_LOG_SQRT_2PI = 0.5 * np.log(2.0 * np.pi)
_SQRT_HALF_PI = np.sqrt(0.5 * np.pi)


def log_h(z):
    """log(z Phi(z) + phi(z)), accurate for every z (no cancellation, no underflow)."""
    z = np.asarray(z, dtype=float)
    out = np.empty_like(z)
    log_phi = -0.5 * z ** 2 - _LOG_SQRT_2PI
    pos = z >= 0
    # z >= 0: no cancellation
    zp = z[pos]
    out[pos] = np.log(zp * np.exp(log_ndtr(zp)) + np.exp(log_phi[pos]))
    mid = (~pos) & (z > -30.0)
    # Phi(z) = phi(z) sqrt(pi/2) erfcx(-z / sqrt 2): h = phi (1 + z sqrt(pi/2) erfcx)
    zm = z[mid]
    out[mid] = log_phi[mid] + np.log1p(zm * _SQRT_HALF_PI * erfcx(-zm / np.sqrt(2.0)))
    far = z <= -30.0
    # h ~ phi(z) (1/z^2 - 3/z^4 + 15/z^6)
    zf = z[far]
    out[far] = log_phi[far] - 2.0 * np.log(-zf) + np.log1p(-3.0 / zf ** 2 + 15.0 / zf ** 4)
    out[np.isneginf(z)] = -np.inf
    return out


def _log_g_diff(upper, lower, mu, sigma):
    """log(G(u) - G(l)) per candidate, box and objective, (p, k, m).

    The box corners take few distinct values per objective (the front's coordinates,
    the reference, -inf): ``log h`` is evaluated on those alone, (p, distinct), and
    gathered per box.
    """
    p, m = mu.shape
    k = upper.shape[0]
    lu, ll = np.empty((p, k, m)), np.empty((p, k, m))
    for j in range(m):
        values, inverse = np.unique(np.concatenate([upper[:, j], lower[:, j]]),
                                    return_inverse=True)
        table = log_h((values[None, :] - mu[:, j:j + 1]) / sigma[:, j:j + 1])
        lu[:, :, j] = table[:, inverse[:k]]
        ll[:, :, j] = table[:, inverse[k:]]
    with np.errstate(divide="ignore", invalid="ignore"):
        diff = lu + np.log1p(-np.exp(np.minimum(ll - lu, 0.0)))
    diff = np.where(np.isneginf(ll), lu, diff)
    return diff + np.log(sigma)[:, None, :]


def log_ehvi(mu, sigma, lower, upper):
    """Log expected hypervolume improvement of Gaussian predictions.

    Parameters
    ----------
    mu, sigma : ndarray (p, m)
        Predicted means and standard deviations of the m objectives at p candidates
        (sigma > 0).
    lower, upper : ndarray (k, m)
        Box decomposition of the non-dominated region (:func:`box_decomposition`).

    Returns
    -------
    ndarray (p,)
        log EHVI (``-inf`` only when no box has volume).
    """
    mu = np.atleast_2d(np.asarray(mu, dtype=float))
    sigma = np.maximum(np.atleast_2d(np.asarray(sigma, dtype=float)), 1e-12)
    terms = _log_g_diff(np.asarray(upper, float), np.asarray(lower, float), mu,
                        sigma).sum(axis=2)  # (p, k)
    return logsumexp(terms, axis=1)


def ehvi(mu, sigma, lower, upper):
    """Expected hypervolume improvement (see :func:`log_ehvi`)."""
    return np.exp(log_ehvi(mu, sigma, lower, upper))


def log_probability_of_feasibility(mu, sigma):
    """Sum over constraints of log P(g <= 0) for Gaussian predictions (p, c)."""
    mu, sigma = np.atleast_2d(mu), np.maximum(np.atleast_2d(sigma), 1e-12)
    if mu.shape[1] == 0:
        return np.zeros(mu.shape[0])
    return log_ndtr(-mu / sigma).sum(axis=1)
