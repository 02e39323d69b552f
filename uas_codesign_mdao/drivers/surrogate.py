"""Universal Kriging surrogates: SMT estimates the hyperparameters, numpy predicts.

SMT's ``KRG`` (universal Kriging: a polynomial trend ``poly`` and a correlation kernel
``corr``) maximizes the likelihood. SMT's own prediction costs about 0.1 s per 1000
points, and a genetic algorithm asks for 10^5 of them per infill, so the posterior is
recomputed here from SMT's fitted correlation lengths, with SMT's normalization,
trend basis, kernel and equations (equal to its ``predict_values`` to rounding, and
to its ``predict_variances`` where SMT's formula is right; tested for every trend and
kernel offered), vectorized over the candidates. Between full fits the
hyperparameters are kept and only the posterior is updated with the new data (a
Cholesky factorization), which is what "warm-starting" buys most of.
"""

import dataclasses
import warnings

import numpy as np
from scipy.linalg import LinAlgError, cholesky, qr, solve_triangular

from .._smt_compat import NoValidStart, krg_class, smt_options, splits_starts

_SQRT3 = np.sqrt(3.0)
_SQRT5 = np.sqrt(5.0)

#: SMT trends implemented by the fast posterior: name -> number of basis functions in d
POLY = {"constant": lambda d: 1, "linear": lambda d: d + 1,
        "quadratic": lambda d: (d + 1) * (d + 2) // 2}
#: SMT kernels implemented by the fast posterior (SMT's pow_exp, with its extra
#: exponent, and the periodic squar_sin_exp are not)
CORR = ("matern52", "matern32", "squar_exp", "abs_exp")
#: the kernels ``corr="auto"`` chooses from, per response, at every likelihood fit
AUTO_KERNELS = ("matern52", "matern32")


def distances(A, B):
    """Per-dimension distances ``|a_j - b_j|`` between the rows of A (p, d) and B (n, d).

    A list of d arrays (p, n): what every kernel below is a function of, so that models
    trained on the same designs share them (:func:`predict_all`).
    """
    return [np.abs(A[:, j:j + 1] - B[None, :, j]) for j in range(A.shape[1])]


def _matern52(dist, theta):
    """SMT's anisotropic Matern 5/2 from per-dimension distances (:func:`distances`).

    ``prod_j (1 + sqrt5 l_j + 5/3 l_j^2) exp(-sqrt5 sum_j l_j)``, ``l_j = theta_j
    |a_j - b_j|``; one pass per dimension over (p, n) arrays (4x faster than
    broadcasting to (p, n, d)).
    """
    r = np.ones_like(dist[0])
    total = np.zeros_like(r)
    for j, d in enumerate(dist):
        ll = theta[j] * d
        r *= 1.0 + ll * (_SQRT5 + (5.0 / 3.0) * ll)
        total += ll
    return r * np.exp(-_SQRT5 * total)


def correlation(corr, A, B, theta, dist=None):
    """SMT's kernel ``corr`` between the rows of A (p, d) and B (n, d), per dimension.

    With ``l_j = theta_j |a_j - b_j|``: ``matern52`` (above), ``matern32`` ``prod_j (1 +
    sqrt3 l_j) exp(-sqrt3 sum_j l_j)``; ``squar_exp`` ``exp(-sum_j theta_j (a_j -
    b_j)^2)`` and ``abs_exp`` ``exp(-sum_j l_j)`` (SMT's ``PowExp`` with power 2 and 1).
    ``dist``: :func:`distances` of A and B, if already computed.
    """
    dist = distances(A, B) if dist is None else dist
    if corr == "matern52":
        return _matern52(dist, theta)
    total = np.zeros_like(dist[0])
    r = np.ones_like(total) if corr == "matern32" else None
    for j, d in enumerate(dist):
        if corr == "squar_exp":
            total += theta[j] * d * d
        else:
            ll = theta[j] * d
            total += ll
            if r is not None:
                r *= 1.0 + _SQRT3 * ll
    if corr == "matern32":
        return r * np.exp(-_SQRT3 * total)
    if corr in ("squar_exp", "abs_exp"):
        return np.exp(-total)
    raise ValueError(f"corr must be one of {CORR}; got {corr!r}")


def regression(poly, X):
    """SMT's trend basis at the rows of X (p, d), in SMT's column order.

    ``constant`` [1]; ``linear`` [1, x_1..x_d]; ``quadratic`` adds ``x_k x_j`` for
    ``j >= k`` (SMT's ``quadratic``).
    """
    ones = np.ones((X.shape[0], 1))
    if poly == "constant":
        return ones
    f = np.hstack([ones, X])
    if poly == "linear":
        return f
    if poly == "quadratic":
        return np.hstack([f] + [X[:, k:k + 1] * X[:, k:] for k in range(X.shape[1])])
    raise ValueError(f"poly must be one of {tuple(POLY)}; got {poly!r}")


@dataclasses.dataclass(frozen=True)
class KrigingPosterior:
    """A fitted Kriging posterior: SMT's normalization and the GLS factors (read-only).

    The output ``y`` is standardized twice, as SMT does: ``ys = (y - y_mean) / y_std``
    (by the surrogate), then ``Y = (ys - ym) / ysd`` (SMT's own, ``ddof=1``); inputs as
    ``Xn = (X - x_offset) / x_scale``.

    Attributes
    ----------
    x_offset, x_scale : ndarray (d,)
    Xn : ndarray (n, d)
        The normalized training designs.
    Y : ndarray (n,)
        The normalized training outputs.
    y_mean, y_std, ym, ysd : float
        The two standardizations of the output.
    sigma2 : float
        The process variance (MLE, of ``Y``).
    gamma, beta : ndarray
        ``R^-1 (Y - F beta)`` and the GLS trend coefficients.
    Ft, G : ndarray
        ``C^-1 F`` and the R factor of its QR (C: the Cholesky factor of R).
    C_inv, G_inv_T, FtC : ndarray
        ``C^-1``, ``G^-T`` and ``G^-T Ft' C^-1``: a prediction is then two matrix
        products per batch of candidates.
    """

    x_offset: np.ndarray
    x_scale: np.ndarray
    Xn: np.ndarray
    Y: np.ndarray
    y_mean: float
    y_std: float
    ym: float
    ysd: float
    sigma2: float
    gamma: np.ndarray
    beta: np.ndarray
    Ft: np.ndarray
    G: np.ndarray
    C_inv: np.ndarray
    G_inv_T: np.ndarray
    FtC: np.ndarray

    @property
    def scale(self):
        """Output units per unit of ``Y`` (the standard deviation's factor)."""
        return self.y_std * self.ysd

    def to_output(self, value):
        """``Y``-scale values (means) in the output's units."""
        return self.y_mean + self.y_std * (self.ym + self.ysd * value)


class KrigingSurrogate:
    """One output's universal Kriging model on inputs in the unit cube.

    Parameters
    ----------
    n_start : int
        Likelihood-optimization starts of a full fit (SMT ``n_start``).
    hyper_opt : str
        SMT's likelihood optimizer ('Cobyla' or 'TNC'). Measured at 139 points in 4-D:
        Cobyla 0.8 s, TNC 2.0 s per start, same optimum.
    poly : {'constant', 'linear', 'quadratic'}
        SMT trend (:data:`POLY`).
    corr : {'matern52', 'matern32', 'squar_exp', 'abs_exp'}
        SMT kernel (:data:`CORR`).
    seed : int
        SMT's random state for the multistart.

    Attributes
    ----------
    theta : ndarray or None
        The correlation lengths of the last full fit (kept by a posterior update).
    smt_nugget : float
        The nugget SMT fitted with (100 machine epsilons); ``nugget`` is the one the
        last factorization used (larger only when it had to be).
    posterior : KrigingPosterior or None
        The fitted posterior.
    smt_model : smt.surrogate_models.KRG or None
        SMT's model of the last full fit when it ran in one part (for comparisons
        with SMT's own prediction, :meth:`smt_predict`).
    """

    def __init__(self, n_start=5, hyper_opt="Cobyla", poly="linear", corr="matern52", seed=0):
        if poly not in POLY:
            raise ValueError(f"poly must be one of {tuple(POLY)}; got {poly!r}")
        if corr not in CORR:
            raise ValueError(f"corr must be one of {CORR}; got {corr!r}")
        self.n_start = int(n_start)
        self.hyper_opt = hyper_opt
        self.poly = poly
        self.corr = corr
        self.seed = int(seed)
        self.theta = None
        self.smt_model = None
        self.posterior = None
        self.smt_nugget = 100.0 * np.finfo(float).eps  # SMT's default, until a fit says

    # ------------------------------------------------------------------ fitting
    def fit(self, X, y, full=True, part=0, parts=1):
        """Fit to (X, y): re-estimate the hyperparameters (``full``) or keep them.

        A full fit starts SMT from the previous correlation lengths (one start) when
        it has them, else from SMT's multistart. ``part``/``parts`` runs only the
        likelihood starts ``part, part + parts, ...`` (SMT draws the same starts in
        every part): :func:`best_fit` of the parts is the fit of all the starts,
        bitwise, so the starts of one surrogate can run in separate processes.
        """
        from smt.surrogate_models import KRG

        X = np.asarray(X, dtype=float)
        y = np.asarray(y, dtype=float).ravel()
        if X.shape[0] < 2:
            raise ValueError("a Kriging fit needs at least 2 points")
        y_mean, y_std = float(np.mean(y)), float(np.std(y))
        if not y_std > 0:
            y_std = 1.0
        ys = (y - y_mean) / y_std
        self.rlf, self.first_best = None, None
        if full or self.theta is None:
            options = dict(poly=self.poly, corr=self.corr, print_global=False,
                           hyper_opt=self.hyper_opt, random_state=self.seed)
            if self.theta is not None:
                options.update(theta0=list(self.theta), n_start=1)
            else:
                options.update(n_start=self.n_start)
            if parts == 1:
                model = KRG(**smt_options(KRG, options))
            else:
                model = krg_class()(**smt_options(KRG, options))
                model.starts = (part, parts)
            model.set_training_values(X, ys)
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                try:
                    model.train()
                except NoValidStart:
                    # none of this part's starts gave a finite likelihood: another
                    # part's best is the fit (as the whole multistart skips them)
                    self.rlf, self.first_best = -np.inf, part
                    return self
            # (a part's model is of a class local to this module: not kept, it would
            # not pickle back from a worker; only smt_predict, for tests, needs it)
            self.smt_model = model if parts == 1 else None
            self.theta = np.array(model.optimal_theta, dtype=float)
            self.smt_nugget = float(model.options["nugget"])
            self.rlf = float(model.optimal_rlf_value)
            self.first_best = getattr(model, "first_best", None)
            if self.first_best is None:
                self.first_best = part
        self._posterior(X, ys, y_mean, y_std)
        return self

    def n_starts(self):
        """Likelihood starts of this surrogate's next full fit (SMT's count).

        1 if this SMT cannot run a part of them (before 2.15: no ``_create_optimizer``).
        """
        if not splits_starts():
            return 1
        # SMT starts from theta0 and one random point, plus an LHS of n_start if > 1
        n = 1 if self.theta is not None else self.n_start
        return 2 + (n if n > 1 else 0)

    def _posterior(self, X, ys, y_mean, y_std):
        # SMT's normalization and GLS equations, with the hyperparameters fixed
        x_offset = X.mean(axis=0)
        scale = X.std(axis=0, ddof=1)
        x_scale = np.where(scale > 0, scale, 1.0)
        Xn = (X - x_offset) / x_scale
        ym, ysd = ys.mean(), ys.std(ddof=1)
        ysd = ysd if ysd > 0 else 1.0
        Y = (ys - ym) / ysd
        n = Xn.shape[0]
        R = correlation(self.corr, Xn, Xn, self.theta)
        C = self._cholesky(R)
        F = regression(self.poly, Xn)
        Ft = solve_triangular(C, F, lower=True)
        Q, G = qr(Ft, mode="economic")
        Yt = solve_triangular(C, Y, lower=True)
        beta = solve_triangular(G, Q.T @ Yt)
        rho = Yt - Ft @ beta
        # explicit inverses of the triangular factors: prediction is then two matrix
        # products per batch of candidates
        C_inv = solve_triangular(C, np.eye(n), lower=True)
        G_inv_T = solve_triangular(G.T, np.eye(G.shape[0]), lower=True)
        self.posterior = KrigingPosterior(
            x_offset=x_offset, x_scale=x_scale, Xn=Xn, Y=Y, y_mean=y_mean, y_std=y_std,
            ym=ym, ysd=ysd, sigma2=float(rho @ rho) / n, gamma=solve_triangular(C.T, rho),
            beta=beta, Ft=Ft, G=G, C_inv=C_inv, G_inv_T=G_inv_T,
            FtC=G_inv_T @ Ft.T @ C_inv)  # FtC: (k, n)

    def _cholesky(self, R):
        """Lower Cholesky factor of R with ``1 + nugget`` on its diagonal.

        SMT's nugget (100 machine epsilons) keeps R positive definite in every case
        measured, exact and 1e-12 near-duplicate designs included. Should rounding still
        break the factorization (the posterior update keeps hyperparameters fitted to
        other data), the nugget grows tenfold, up to 1e-6, with a warning, instead of
        ending the run; ``self.nugget`` is the one used.
        """
        diagonal = np.diag_indices(R.shape[0])
        nugget = self.smt_nugget
        while True:
            R[diagonal] = 1.0 + nugget
            try:
                C = cholesky(R, lower=True)
            except LinAlgError:
                if nugget >= 1e-6:
                    raise LinAlgError(f"Kriging correlation matrix ({self.corr}, theta "
                                      f"{self.theta}) is not positive definite even with a "
                                      f"nugget of {nugget:.1e}") from None
                nugget = max(10.0 * nugget, 1e-15)
                continue
            if nugget != self.smt_nugget:
                warnings.warn(f"Kriging correlation matrix not positive definite with SMT's "
                              f"nugget {self.smt_nugget:.1e} (near-duplicate designs?): "
                              f"factorized with {nugget:.1e}", RuntimeWarning, stacklevel=3)
            self.nugget = nugget
            return C

    # --------------------------------------------------------------- prediction
    def predict(self, X, _dist=None):
        """Posterior mean and standard deviation at X (p, d), in the output's units."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        post = self.posterior
        Xn = (X - post.x_offset) / post.x_scale
        r = correlation(self.corr, Xn, post.Xn, self.theta, _dist)  # (p, n)
        f = regression(self.poly, Xn)
        mean = f @ post.beta + r @ post.gamma
        rt = post.C_inv @ r.T                                                    # (n, p)
        u = post.FtC @ r.T - post.G_inv_T @ f.T
        mse = post.sigma2 * (1.0 - np.sum(rt ** 2, axis=0) + np.sum(u ** 2, axis=0))
        scale = post.y_std * post.ysd
        mean = post.y_mean + post.y_std * (post.ym + post.ysd * mean)
        return mean, np.sqrt(np.maximum(mse, 0.0)) * scale

    def leave_one_out(self):
        """Leave-one-out predictions at the training designs, hyperparameters fixed.

        For each training point i, the mean and standard deviation at its design of
        the posterior on the other points, with the same correlation lengths, nugget
        and input normalization, the trend coefficients and the process variance
        re-estimated (SMT's GLS and MLE) on the n - 1 points. Closed form (Dubrule
        1983, universal Kriging): with ``P = R^-1 - R^-1 F (F' R^-1 F)^-1 F' R^-1``
        and ``a = P y`` (= the posterior's ``gamma``), the left-out residual is
        ``a_i / P_ii``, the kriging variance ``1 / P_ii`` (prior ``1 + nugget``) and
        ``y' P y`` drops by ``a_i^2 / P_ii``, so the n - 1 point process variance is
        ``(n sigma2 - a_i^2 / P_ii) / (n - 1)``; equal to refitting without the point
        (tested to 1e-8).

        Returns
        -------
        (ndarray, ndarray)
            Means and standard deviations (n,), in the output's units.
        """
        post = self.posterior
        n = post.Xn.shape[0]
        if n < 2 + post.G.shape[0]:
            raise ValueError(f"leave-one-out needs more than {1 + post.G.shape[0]} points "
                             f"for the {self.poly} trend; got {n}")
        # P = C^-T (I - Q Q') C^-1 with Q = Ft G^-1, so P = C_inv' C_inv - FtC' FtC
        p_diag = np.sum(post.C_inv ** 2, axis=0) - np.sum(post.FtC ** 2, axis=0)
        a = post.gamma
        mean = post.Y - a / p_diag
        sigma2 = (n * post.sigma2 - a ** 2 / p_diag) / (n - 1)
        mse = np.maximum(sigma2, 0.0) * np.maximum(1.0 / p_diag - self.nugget, 0.0)
        scale = post.y_std * post.ysd
        return (post.y_mean + post.y_std * (post.ym + post.ysd * mean),
                np.sqrt(mse) * scale)

    def smt_predict(self, X):
        """SMT's own prediction with the last full fit's model (for tests)."""
        if self.smt_model is None:
            raise RuntimeError("no SMT model kept: the last full fit ran in parts")
        X = np.atleast_2d(np.asarray(X, dtype=float))
        mean = self.smt_model.predict_values(X).ravel()
        var = self.smt_model.predict_variances(X).ravel()
        post = self.posterior
        return (post.y_mean + post.y_std * mean,
                np.sqrt(np.maximum(var, 0.0)) * post.y_std)


def predict_all(models, X):
    """``[m.predict(X) for m in models]``, distances shared by models of the same data.

    Models fitted to the same designs normalize them alike, so the per-dimension
    distances between X and the designs (a third of a prediction's cost) are computed
    once for all of them (the driver's objectives, constraints and success model).
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    shared = {}
    out = []
    for m in models:
        post = m.posterior
        key = (post.Xn.shape, post.x_offset.tobytes(), post.x_scale.tobytes())
        if key not in shared:
            shared[key] = (post.Xn, distances((X - post.x_offset) / post.x_scale, post.Xn))
        Xn, dist = shared[key]
        out.append(m.predict(X, dist if np.array_equal(Xn, post.Xn) else None))
    return out


def fitted(model, X, y, full, part=0, parts=1):
    """``model.fit(X, y, full, part, parts)``, returned: a task for an evaluator's map.

    In a worker process the model is a copy; the fitted copy is what comes back.
    """
    return model.fit(X, y, full=full, part=part, parts=parts)


def best_fit(parts):
    """The fit of all the starts from the fits of their parts (``fit(part=k)``).

    SMT keeps the first start with the lowest minus log likelihood; so does this (the
    highest likelihood, ties to the part whose best start came first).
    """
    if len(parts) == 1:
        return parts[0]
    best = min(parts, key=lambda m: (-m.rlf, m.first_best))
    if best.rlf == -np.inf:
        raise ValueError("Kriging likelihood optimization: no start gave a finite "
                         "likelihood")
    return best


def loo_log_density(model, y):
    """Sum over the training points of the leave-one-out log predictive density.

    ``sum_i log N(y_i; m_(-i), s_(-i)^2)`` with :meth:`KrigingSurrogate.leave_one_out`
    (hyperparameters fixed): the cross-validated likelihood that ranks kernels fitted
    to the same data (Rasmussen & Williams 2006, section 5.4.2). ``y``: the values the
    model was fitted to.
    """
    from scipy.stats import norm

    y = np.asarray(y, dtype=float).ravel()
    mean, sd = model.leave_one_out()
    # an interpolated duplicate has zero left-out variance: floor it, relative to y
    sd = np.maximum(sd, 1e-9 * max(float(np.std(y)), 1e-300))
    return float(np.sum(norm.logpdf(y, mean, sd)))


def loo_metrics(y, mean, sd, scale=1.0):
    """Accuracy of leave-one-out predictions (``mean``, ``sd``) of true values ``y``.

    Parameters
    ----------
    y, mean, sd : ndarray (n,)
    scale : float
        Units of ``y`` per reported unit: ``loo_rmse`` is divided by it (the driver
        passes ``|scaler|`` to report model units).

    Returns
    -------
    dict
        ``loo_rmse``; ``loo_rmse_normalized`` (RMSE / std(y)); ``loo_r2`` (1 - SSE /
        SST); ``loo_coverage_95`` (fraction of ``|y - mean| <= 1.96 sd``); ``n``. NaN
        where undefined (no points; constant y for the normalized ones).
    """
    y, mean, sd = (np.asarray(v, dtype=float).ravel() for v in (y, mean, sd))
    n = int(y.size)
    if n == 0:
        return {"loo_rmse": np.nan, "loo_rmse_normalized": np.nan, "loo_r2": np.nan,
                "loo_coverage_95": np.nan, "n": 0}
    error = y - mean
    rmse = float(np.sqrt(np.mean(error ** 2)))
    spread = float(np.std(y))
    sst = float(np.sum((y - np.mean(y)) ** 2))
    return {"loo_rmse": rmse / float(scale),
            "loo_rmse_normalized": rmse / spread if spread > 0 else np.nan,
            "loo_r2": 1.0 - float(np.sum(error ** 2)) / sst if sst > 0 else np.nan,
            "loo_coverage_95": float(np.mean(np.abs(error) <= 1.96 * sd)),
            "n": n}
