"""Structured derivatives of the lifted trajectory NLP (IPOPT's Jacobian and Hessian).

Used by :class:`~uas_codesign_mdao.flight.nlp.TrajectoryNLP` when it is built: every
flat-map constraint row and objective term depends on one grid point's jet and the
flight time only, so the derivatives are assembled from one compiled grid-point block.
"""

import casadi as ca
import numpy as np

from .dynamics import NUM_COEFFICIENTS
from .flatness import INDEX, JET_SIZE, compiled, flat_map


def _grid_blocks(nlp):
    """The per-grid-point pieces of the lifted NLP, for its structured derivatives.

    Every flat-map row and every objective term depends on one grid point's jet
    and T_f only, u = (jet, T_f). Returns the point's symbols, the flat-map outputs
    the constraints use, and, per constraint row, where it comes from.
    """
    source = np.array(nlp.row_source, dtype=float).reshape(-1, 3)
    used = sorted({int(r) for r in source[:, 0] if r >= 0})
    y, Tf, k = ca.SX.sym("y", JET_SIZE), ca.SX.sym("Tf"), ca.SX.sym("k", NUM_COEFFICIENTS)
    s = nlp.basis.tau_end / Tf
    out = flat_map(nlp.vehicle)(y, s, k)
    iT, iY = nlp.n_c, nlp.n_c + 1 + nlp.nt
    # z index of u entry a at grid point i: T_f (a = 15) precedes the jets
    u_index = np.concatenate([iY + np.arange(JET_SIZE), [iT]])

    def z_of(a, points):
        return u_index[a] + np.where(a < JET_SIZE, JET_SIZE * points, 0)

    return dict(source=source, used=used, slot={r: n for n, r in enumerate(used)},
                y=y, Tf=Tf, k=k, s=s, out=out, u=ca.vertcat(y, Tf), z_of=z_of,
                iT=iT, iY=iY)

def _scatter(shape, rows, cols):
    """Sparsity with entries (rows, cols), and a 0/1 matrix mapping values onto it."""
    sp = ca.Sparsity.triplet(shape[0], shape[1], rows.tolist(), cols.tolist())
    sr, sc = (np.array(v, dtype=int) for v in sp.get_triplet())
    # nonzeros are stored column-major: their linear indices are sorted
    nzi = np.searchsorted(sr + shape[0] * sc, rows + shape[0] * cols)
    gather = ca.DM(ca.Sparsity.triplet(sp.nnz(), len(rows), nzi.tolist(),
                                       list(range(len(rows)))), 1.0)
    return sp, sr, sc, gather

def structured_derivatives(nlp, zhat, params, g_scaled, trap):
    """IPOPT's constraint Jacobian and Lagrangian Hessian, assembled from grid blocks.

    CasADi's own derivatives of the inlined NLP interpret about 2 million
    operations for the Hessian and 0.7 million for the Jacobian. Here one grid
    point's block (the Hessian's 16 x 16, about 19k operations) is a CasADi
    function compiled to C like the flat map (:func:`~.flatness.compiled`), mapped
    over the grid and scattered into place; the few other constraints (targets,
    terrain, end speeds, linear rows) keep CasADi's derivatives. Both equal
    CasADi's to rounding (tested); the Hessian is 9x faster to evaluate.

    Returns
    -------
    (casadi.Function, casadi.Function)
        ``jac_g(x, p) -> (g, jac_g_x)`` and ``hess_lag(x, p, lam_f, lam_g) -> triu``.
    """
    N, nz, ng = nlp.grid_size, zhat.numel(), g_scaled.numel()
    G = _grid_blocks(nlp)
    source, used, slot, z_of = G["source"], G["used"], G["slot"], G["z_of"]
    n_mu = len(used)
    out_rows = np.flatnonzero(source[:, 0] >= 0)
    rest = np.flatnonzero(source[:, 0] < 0)

    x, p = ca.MX.sym("x", nz), ca.MX.sym("p", params.numel())
    lam_f, lam_g = ca.MX.sym("lam_f"), ca.MX.sym("lam_g", ng)
    nk = NUM_COEFFICIENTS  # the parameters: k, then D, J0, gscale
    D, J0, gscale = p[nk:nk + nz], p[nk + nz], p[nk + 1 + nz:]
    z = D * x
    jets = ca.reshape(z[G["iY"]:], JET_SIZE, N)
    Dl = lambda idx: D[np.asarray(idx, dtype=int).tolist()]  # noqa: E731

    # the rest: CasADi's derivatives, rows of the flat map zeroed
    g_rest = ca.SX.zeros(ng)
    g_rest[rest.tolist()] = g_scaled[rest.tolist()]
    lam_s = ca.SX.sym("lam_g", ng)
    J_rest = ca.Function("jac_rest", [zhat, params], [ca.jacobian(g_rest, zhat)])(x, p)
    L_rest = ca.dot(lam_s[rest.tolist()], g_scaled[rest.tolist()])
    H_rest = ca.Function("hess_rest", [zhat, params, lam_s],
                         [ca.triu(ca.hessian(L_rest, zhat)[0])])(x, p, lam_g)

    # Jacobian rows of the flat-map constraints: d out_j / d u at their points
    Jp = ca.jacobian(G["out"][used], G["u"])
    jr, jc = (np.array(v, dtype=int) for v in Jp.sparsity().get_triplet())
    jac_block = compiled(ca.Function("jac_point", [G["y"], G["Tf"], G["k"]],
                                     [ca.vertcat(*Jp.nonzeros())]))
    # entries: for each flat-map row r, the block entries of its output
    by_out = {o: np.flatnonzero(jr == slot[o]) for o in used}
    e_rows, e_cols, e_src = [], [], []
    ne_j = len(jr)
    for r in out_rows:
        o, i = int(source[r, 0]), int(source[r, 1])
        e = by_out[o]
        e_rows.append(np.full(len(e), r))
        e_cols.append(z_of(jc[e], i))
        e_src.append(e + ne_j * i)
    e_rows, e_cols, e_src = (np.concatenate(v) for v in (e_rows, e_cols, e_src))
    sp, sr, sc, gather = _scatter((ng, nz), e_rows, e_cols)
    pick = ca.DM(ca.Sparsity.triplet(len(e_src), ne_j * N, list(range(len(e_src))),
                                     e_src.tolist()), 1.0)
    weight = source[:, 2]  # 1 / the row's scale
    Jb = ca.vec(jac_block.map(N)(jets, z[G["iT"]], p[:nk]))
    values = ca.mtimes(ca.mtimes(gather, pick), Jb) * weight[sr] / gscale[sr.tolist()] \
        * Dl(sc)
    g_fun = ca.Function("g", [zhat, params], [g_scaled])
    jac_g = ca.Function("nlp_jac_g", [x, p], [g_fun(x, p), ca.MX(sp, values) + J_rest],
                        ["x", "p"], ["g", "jac_g_x"])

    # Hessian: L_i = mu . out(u) + c T_f / tau_end integrand(u) per grid point
    mu, c = ca.SX.sym("mu", n_mu), ca.SX.sym("c")
    L = ca.dot(mu, G["out"][used]) + c * G["Tf"] / nlp.basis.tau_end * nlp.integrand(
        G["y"], G["s"], G["out"][INDEX["thrust"]])
    H = ca.triu(ca.hessian(L, G["u"])[0])
    hr, hc = (np.array(v, dtype=int) for v in H.sparsity().get_triplet())
    hess_block = compiled(ca.Function("hess_point", [G["y"], G["Tf"], G["k"], mu, c],
                                      [ca.vertcat(*H.nonzeros())]))
    pts = np.repeat(np.arange(N), len(hr))
    za, zb = z_of(np.tile(hr, N), pts), z_of(np.tile(hc, N), pts)
    sp, sr, sc, gather = _scatter((nz, nz), np.minimum(za, zb), np.maximum(za, zb))
    # multipliers of the flat-map rows over their scales, per output and point
    mu_index = [slot[int(source[r, 0])] + n_mu * int(source[r, 1]) for r in out_rows]
    gather_mu = ca.DM(ca.Sparsity.triplet(n_mu * N, ng, mu_index, out_rows.tolist()),
                      source[out_rows, 2])
    Hb = hess_block.map(N)(jets, z[G["iT"]], p[:nk],
                           ca.reshape(ca.mtimes(gather_mu, lam_g / gscale), n_mu, N),
                           lam_f / J0 * ca.DM(trap).T)
    values = ca.mtimes(gather, ca.vec(Hb)) * Dl(sr) * Dl(sc)
    hess_lag = ca.Function("nlp_hess_l", [x, p, lam_f, lam_g], [ca.MX(sp, values) + H_rest],
                           ["x", "p", "lam_f", "lam_g"], ["triu_hess_gamma_x_x"])
    return jac_g, hess_lag
