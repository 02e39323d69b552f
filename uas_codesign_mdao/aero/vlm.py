"""Horseshoe vortex-lattice solver of AVL's class, for one flat mirrored surface.

Pure numpy, no OpenMDAO. The modelling follows AVL (Drela & Youngren):

* horseshoe vortices with the bound leg on the element's AVL vortex station and
  trailing legs to infinity along +x (geometry axes: x aft, y right, z up);
* flow tangency at AVL's control stations, with the normals tilted by the strip
  incidence and by control deflections (rotation about the hinge line), not by
  moving the lattice; as in AVL, a deflection rotates the normal where it meets
  the freestream and rotation, while the influence matrix keeps the undeflected
  normals (so control derivatives carry no induced-velocity-times-rotation term);
* Kutta-Joukowski forces on the bound legs with the full local velocity
  (freestream, rotation and induced), which is what makes the small yaw
  stiffness of a finless wing (Cn_beta from induced-drag asymmetry) come out;
* induced drag and span efficiency in the Trefftz plane;
* lateral derivatives in stability axes, moments about the reference point.

The geometry is planar (z = 0), so every induced velocity is normal to the plane and
only its z component is computed. The mirrored system splits exactly into a
symmetric and an antisymmetric half of the unknowns; each half is LU-factorized
once and reused for all its right-hand sides (symmetric: alpha, pitch rate,
elevator; antisymmetric: sideslip, roll and yaw rate, aileron). All derivatives
are linearizations about the cruise point and are per radian (rates per unit
nondimensional rate pb/2V, qc/2V, rb/2V, as in AVL).

All arithmetic is complex-step safe.
"""

import numpy as np
import scipy.linalg as sla
from threadpoolctl import ThreadpoolController

from .geometry import PlanformOptions, build_lattice, planform_properties

_FOUR_PI = 4.0 * np.pi
_DEG = np.pi / 180.0  # np.deg2rad rejects complex-step values
# |r1 x r2| below this times |r0|^2 means the point lies on the leg's line (rounding
# only); any real lattice point off the line is orders of magnitude above it.
_COLLINEAR = 1e-10

#: Quantities returned by :func:`solve_vlm`, with units ("1/rad" for derivatives).
VLM_OUTPUTS = {
    "CL": ("-", "lift coefficient at the cruise point (near field)"),
    "CL_alpha": ("1/rad", "lift-curve slope"),
    "CD_near": ("-", "near-field induced drag coefficient (Kutta-Joukowski)"),
    "CDi": ("-", "induced drag coefficient in the Trefftz plane"),
    "CL_ff": ("-", "lift coefficient in the Trefftz plane"),
    "e": ("-", "span efficiency CL_ff^2/(pi AR CDi)"),
    "Cm": ("-", "pitching moment coefficient about the reference point"),
    "Cm_alpha": ("1/rad", "pitch stiffness about the reference point"),
    "CN_alpha": ("1/rad", "slope of the body normal-force coefficient (moment transfer)"),
    "x_np": ("m", "neutral point, x_ref - MAC Cm_alpha / CL_alpha (AVL's definition)"),
    "static_margin": ("-", "(x_np - x_ref)/MAC"),
    "CY_beta": ("1/rad", "side-force derivative"),
    "Cn_beta": ("1/rad", "yaw stiffness, stability axes"),
    "Cl_beta": ("1/rad", "dihedral effect, stability axes"),
    "Cn_beta_body": ("1/rad", "yaw stiffness, body axes"),
    "Cl_beta_body": ("1/rad", "dihedral effect, body axes"),
    "Cl_p": ("1/rad", "roll damping (stability axes, per pb/2V)"),
    "Cm_q": ("1/rad", "pitch damping (per qc/2V)"),
    "Cn_r": ("1/rad", "yaw damping (stability axes, per rb/2V)"),
    "CL_de": ("1/rad", "lift per symmetric elevon deflection (trailing edge down)"),
    "Cm_de": ("1/rad", "pitching moment per symmetric elevon deflection"),
    "Cl_da": ("1/rad", "rolling moment per antisymmetric elevon deflection, stability axes"),
    "Cn_da": ("1/rad", "yawing moment per antisymmetric elevon deflection, stability axes"),
    "Cl_da_body": ("1/rad", "rolling moment per antisymmetric deflection, body axes"),
    "Cn_da_body": ("1/rad", "yawing moment per antisymmetric deflection, body axes"),
}


# Pairs (point, vortex) per block of the influence kernel: keeps the block's
# temporaries in cache.
_BLOCK_PAIRS = 1 << 15
_blas = None


def _single_threaded_blas():
    """Context running BLAS on one thread.

    The factorizations are small; threaded OpenBLAS gains nothing on them and, when
    the two cores are busy with other work (parallel evaluations), thrashes.
    """
    global _blas
    if _blas is None:
        _blas = ThreadpoolController()
    return _blas.limit(limits=1, user_api="blas")


def _horseshoe_w(px, py, ax, ay, bx, by):
    """Normal velocity at points P induced by unit horseshoes A -> B (planar, legs +x).

    The plain per-horseshoe form, used by the unsplit reference solver; arrays
    broadcast (points as columns, vortices as rows).
    """
    r1x, r1y = px - ax, py - ay
    r2x, r2y = px - bx, py - by
    n1 = np.sqrt(r1x * r1x + r1y * r1y)
    n2 = np.sqrt(r2x * r2x + r2y * r2y)
    r0x, r0y = bx - ax, by - ay
    dot = r0x * (r1x / n1 - r2x / n2) + r0y * (r1y / n1 - r2y / n2)
    cross = r1x * r2y - r1y * r2x
    collinear = np.abs(np.real(cross)) <= _COLLINEAR * (r0x * r0x + r0y * r0y)
    bound = np.where(collinear, 0.0, dot / np.where(collinear, 1.0, cross))
    trail = (1.0 + r2x / n2) / r2y - (1.0 + r1x / n1) / r1y
    return (bound + trail) / _FOUR_PI


def _lattice_w(px, py, nx, ny, r0x, r0y, out):
    """Normal velocity at a block of points from all horseshoes of a lattice and mirror.

    Neighbouring strips share their bound-leg end points, so the distances, unit
    vectors and semi-infinite-leg terms are computed once per lattice node
    ``(ns + 1, nc)`` and differenced along the span: about half the work of a
    per-horseshoe kernel.

    Parameters
    ----------
    px, py : ndarray (m, 1, 1, 1)
        Points.
    nx, ny : ndarray (1, 2, ns + 1, nc)
        Lattice nodes of the right half (index 0) and of the mirror image (index 1).
    r0x, r0y : ndarray (ns, nc)
        Bound legs of the right half.
    out : ndarray (m, 2, ns, nc)
        Receives w per unit circulation: right-half horseshoes, then their images.
    """
    rx = px - nx
    ry = py - ny
    inv = rx * rx
    inv += ry * ry
    np.sqrt(inv, out=inv)
    np.divide(1.0, inv, out=inv)
    ux = rx * inv
    uy = np.multiply(ry, inv, out=inv)
    trail = ux + 1.0
    trail /= ry
    # right half: A = node s, B = node s + 1; the image: A' = node s + 1, B' = node s
    # with its leg B' - A' = (-r0x, r0y)
    d, m = out[:, 0], out[:, 1]
    for res, a, b, sx in ((d, slice(None, -1), slice(1, None), 1.0),
                          (m, slice(1, None), slice(None, -1), -1.0)):
        k = 0 if sx > 0 else 1
        dot = (ux[:, k, a] - ux[:, k, b]) * (sx * r0x)
        dot += (uy[:, k, a] - uy[:, k, b]) * r0y
        cross = rx[:, k, a] * ry[:, k, b] - ry[:, k, a] * rx[:, k, b]
        # A point on the line of a leg (its own force point, or another strip's on
        # a straight panel) stays on it for every design: velocity and derivative
        # are exactly zero there, which a regularizing core would spoil under the
        # complex step.
        collinear = np.abs(cross.real) <= _COLLINEAR * (r0x * r0x + r0y * r0y)
        np.putmask(cross, collinear, 1.0)
        dot /= cross
        np.putmask(dot, collinear, 0.0)
        # semi-infinite legs along +x: from infinity into A, from B out to infinity
        dot += trail[:, k, b]
        dot -= trail[:, k, a]
        np.multiply(dot, 1.0 / _FOUR_PI, out=res)
    return out


def influence_matrices(points, rv1, rv2):
    """Normal-velocity influence of the right half and of its mirror image.

    Parameters
    ----------
    points : ndarray (M, 3)
        Evaluation points on the right half.
    rv1, rv2 : ndarray (ns, nc, 3)
        Bound-leg ends of the right-half horseshoes; neighbouring strips share ends
        (``rv2[s] == rv1[s + 1]``), as every lattice of ``make_lattice`` does.

    Returns
    -------
    direct, mirror : ndarray (M, ns * nc)
        w per unit circulation of horseshoe j and of its mirror image (bound leg
        reversed, so that equal circulation gives equal lift).
    """
    ns, nc = rv1.shape[:2]
    nodes = np.concatenate([rv1, rv2[-1:]], axis=0)  # (ns + 1, nc, 3)
    nx = np.stack([nodes[..., 0], nodes[..., 0]])[None]
    ny = np.stack([nodes[..., 1], -nodes[..., 1]])[None]
    r0x = rv2[..., 0] - rv1[..., 0]
    r0y = rv2[..., 1] - rv1[..., 1]
    m = points.shape[0]
    dtype = np.result_type(points, rv1, float)
    out = np.empty((m, 2, ns, nc), dtype=dtype)
    px = points[:, 0, None, None, None]
    py = points[:, 1, None, None, None]
    step = max(1, _BLOCK_PAIRS // (2 * ns * nc))
    for i in range(0, m, step):
        sl = slice(i, min(m, i + step))
        _lattice_w(px[sl], py[sl], nx, ny, r0x, r0y, out[sl])
    return out[:, 0].reshape(m, ns * nc), out[:, 1].reshape(m, ns * nc)


def _cross(a, b):
    """Row-wise cross product of (N, 3) arrays (np.cross costs more than the maths)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape), dtype=np.result_type(a, b))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def _freestream(alpha):
    ca, sa = np.cos(alpha), np.sin(alpha)
    return np.array([ca, 0.0 * ca, sa])


def _rotation_velocity(omega_g, r, r_ref):
    """Relative air velocity -omega x (r - r_ref) at points r (N, 3)."""
    d = r - r_ref
    return -_cross(omega_g[None, :], d)


def _kj_force(gamma, vel, leg):
    """Kutta-Joukowski force per unit density, gamma (V x l), rows of (N, 3)."""
    return gamma[:, None] * _cross(vel, leg)


def solve_vlm(taper, sweep_le, twist_tip, control_fraction, alpha=6.0, options=None):
    """Analyse one design at the cruise point.

    Parameters
    ----------
    taper, sweep_le, twist_tip, control_fraction : float
        Design variables (sweep and twist in deg).
    alpha : float
        Angle of attack of the cruise point [deg] (sideslip, rates and deflections
        are zero; the speed and density do not enter the coefficients).
    options : PlanformOptions, optional
        Fixed parameters and panel counts; ``options.x_cg`` (the CG) is the moment
        reference point of every moment and moment derivative.

    Returns
    -------
    dict
        The quantities of :data:`VLM_OUTPUTS` plus the planform reference values
        ``S``, ``b``, ``AR``, ``mac``, ``x_le_mac`` and ``x_ref`` (= ``options.x_cg``).
    """
    opts = options or PlanformOptions()
    lat = build_lattice(taper, sweep_le, twist_tip, control_fraction, opts)
    geo = planform_properties(taper, sweep_le, control_fraction, opts)
    out = solve_lattice(lat, geo.S, opts.span, geo.mac, opts.x_cg, alpha)
    out["x_le_mac"] = geo.x_le_mac
    return out


def solve_lattice(lat, S, b, c, x_ref, alpha=6.0):
    """Solve a mirrored lattice at one angle of attack; all linear derivatives.

    Parameters
    ----------
    lat : Lattice
        Right-semispan lattice (see :func:`~uas_codesign_mdao.aero.geometry.make_lattice`).
    S, b, c : float
        Reference area [m^2], span [m] and chord [m] of the whole aircraft.
    x_ref : float
        Moment reference point [m].
    alpha : float
        Angle of attack [deg].

    Returns
    -------
    dict
        The quantities of :data:`VLM_OUTPUTS` and ``S``, ``b``, ``AR``, ``mac``,
        ``x_ref``.
    """
    a = alpha * _DEG
    AR = b * b / S
    ca, sa = np.cos(a), np.sin(a)
    ns, nc = lat.shape
    n = ns * nc

    rv1 = lat.rv1.reshape(n, 3)
    rv2 = lat.rv2.reshape(n, 3)
    rv = lat.rv.reshape(n, 3)
    rc = lat.rc.reshape(n, 3)
    nrm = lat.normal.reshape(n, 3)
    leg = rv2 - rv1
    r_ref = np.array([x_ref, 0.0, 0.0])

    # influence of the right half and its image, at control and force points
    cd, cm = influence_matrices(rc, lat.rv1, lat.rv2)
    fd, fm = influence_matrices(rv, lat.rv1, lat.rv2)
    aic_sym = nrm[:, 2:3] * (cd + cm)
    aic_anti = nrm[:, 2:3] * (cd - cm)
    w_sym = fd + fm
    w_anti = fd - fm
    with _single_threaded_blas():
        lu_sym = sla.lu_factor(aic_sym, check_finite=False)
        lu_anti = sla.lu_factor(aic_anti, check_finite=False)

    # base state and the symmetric / antisymmetric right-hand sides, all at once
    u0 = _freestream(a)
    du_alpha = np.array([-sa, 0.0 * sa, ca])
    du_beta = np.array([0.0 * sa, -1.0 + 0.0 * sa, 0.0 * sa])
    # body-axis rates (geometry axes flip x and z) per unit nondimensional rate
    om_q = np.array([0.0, 2.0 / c, 0.0]) * (1.0 + 0.0 * sa)
    om_p = np.array([-ca, 0.0 * ca, -sa]) * (2.0 / b)  # stability-axis roll rate
    om_r = np.array([sa, 0.0 * sa, -ca]) * (2.0 / b)  # stability-axis yaw rate

    # elevon normal rotation about the hinge line (right half; trailing edge down)
    h = lat.hinge_axis
    ep = nrm - (nrm @ h)[:, None] * h[None, :]
    dn = _cross(h[None, :], ep) * lat.deflected.reshape(n, 1)

    du_q_c = _rotation_velocity(om_q, rc, r_ref)
    du_p_c = _rotation_velocity(om_p, rc, r_ref)
    du_r_c = _rotation_velocity(om_r, rc, r_ref)
    # base state first, then alpha, q, elevator: one solve with the symmetric LU
    rhs_sym = np.stack(
        [-(nrm @ u0), -(nrm @ du_alpha), -np.sum(nrm * du_q_c, axis=1), -(dn @ u0)],
        axis=1,
    )
    rhs_anti = np.stack(
        [-(nrm @ du_beta), -np.sum(nrm * du_p_c, axis=1), -np.sum(nrm * du_r_c, axis=1),
         -(dn @ u0)],
        axis=1,
    )
    sol_sym = sla.lu_solve(lu_sym, rhs_sym, check_finite=False)
    gamma0, dg_sym = sol_sym[:, 0], sol_sym[:, 1:]
    dg_anti = sla.lu_solve(lu_anti, rhs_anti, check_finite=False)
    vel_f0 = u0[None, :] + np.outer(w_sym @ gamma0, [0.0, 0.0, 1.0])

    arm = rv - r_ref
    f0 = _kj_force(gamma0, vel_f0, leg)
    # all seven perturbations at once: (alpha, q, de | beta, p, r, da)
    keys = ("alpha", "q", "de", "beta", "p", "r", "da")
    dgam = np.concatenate([dg_sym, dg_anti], axis=1).T  # (7, n)
    dvel = np.zeros((7, n, 3), dtype=np.result_type(dgam, rv))
    dvel[0] += du_alpha
    dvel[1] = _rotation_velocity(om_q, rv, r_ref)
    dvel[3] += du_beta
    dvel[4] = _rotation_velocity(om_p, rv, r_ref)
    dvel[5] = _rotation_velocity(om_r, rv, r_ref)
    dvel[:3, :, 2] += (w_sym @ dg_sym).T
    dvel[3:, :, 2] += (w_anti @ dg_anti).T
    df = dgam[:, :, None] * _cross(vel_f0, leg)[None] + gamma0[None, :, None] * _cross(dvel, leg)
    d = dict(zip(keys, zip(df.sum(axis=1), _cross(arm, df).sum(axis=1))))

    # whole-aircraft coefficients: symmetric quantities are twice the right half's
    # x, z force and y moment, antisymmetric ones twice its y force, x and z moment
    qs = 0.5 * S  # dynamic pressure over density at unit speed, times S
    F0 = 2.0 * f0.sum(axis=0) / qs
    M0 = 2.0 * _cross(arm, f0).sum(axis=0) / qs
    out = {}
    out["CL"] = -F0[0] * sa + F0[2] * ca
    out["CD_near"] = F0[0] * ca + F0[2] * sa
    out["Cm"] = M0[1] / c
    Fa, Ma = (2.0 * v / qs for v in d["alpha"])
    out["CL_alpha"] = -Fa[0] * sa + Fa[2] * ca - out["CD_near"]
    out["CN_alpha"] = Fa[2]
    out["Cm_alpha"] = Ma[1] / c
    out["x_np"] = x_ref - c * out["Cm_alpha"] / out["CL_alpha"]
    out["static_margin"] = (out["x_np"] - x_ref) / c
    Fq, Mq = (2.0 * v / qs for v in d["q"])
    out["Cm_q"] = Mq[1] / c
    Fe, Me = (2.0 * v / qs for v in d["de"])
    out["CL_de"] = -Fe[0] * sa + Fe[2] * ca
    out["Cm_de"] = Me[1] / c

    def lateral(key):
        F, M = (2.0 * v / qs for v in d[key])
        cl_b = -M[0] / b
        cn_b = -M[2] / b
        return F[1], cl_b, cn_b, cl_b * ca + cn_b * sa, cn_b * ca - cl_b * sa

    cy, clb, cnb, cls, cns = lateral("beta")
    out.update(CY_beta=cy, Cl_beta=cls, Cn_beta=cns, Cl_beta_body=clb, Cn_beta_body=cnb)
    out["Cl_p"] = lateral("p")[3]
    out["Cn_r"] = lateral("r")[4]
    _, clb, cnb, cls, cns = lateral("da")
    out.update(Cl_da=cls, Cn_da=cns, Cl_da_body=clb, Cn_da_body=cnb)

    cl_ff, cd_ff = _trefftz(lat, gamma0.reshape(ns, nc).sum(axis=1), S)
    out["CL_ff"] = cl_ff
    out["CDi"] = cd_ff
    out["e"] = cl_ff * cl_ff / (np.pi * AR * cd_ff)
    out.update(S=S, b=b, AR=AR, mac=c, x_ref=x_ref)
    return out


def _trefftz(lat, strip_gamma, S):
    """Lift and induced drag from the trailing vortex sheet (planar wake).

    The trailing vortex at strip edge k (k = 1..ns) carries +x vorticity
    G_{k-1} - G_k; the one at the root cancels against its mirror image. The
    normal wash is taken at the strips' control stations, as AVL does.
    """
    y = lat.y_edges
    shed = strip_gamma - np.concatenate([strip_gamma[1:], [0.0 * strip_gamma[0]]])
    yk = y[1:]
    yc = lat.y_cp
    w = (1.0 / (yc[:, None] - yk[None, :]) - 1.0 / (yc[:, None] + yk[None, :])) @ shed
    w = w / (2.0 * np.pi)
    dy = np.diff(y)
    cl = 4.0 * np.sum(strip_gamma * dy) / S
    cd = -2.0 * np.sum(strip_gamma * w * dy) / S
    return cl, cd


def _rotate(v, axis, angle):
    """Rodrigues rotation of rows v about unit axis by angle (per row)."""
    angle = np.asarray(angle)[..., None]
    kxv = _cross(axis[None, :], v)
    kdv = (v @ axis)[..., None]
    return v * np.cos(angle) + kxv * np.sin(angle) + axis[None, :] * kdv * (1 - np.cos(angle))


def solve_lattice_full(lat, S, b, c, x_ref, alpha=6.0, beta=0.0, rates=(0.0, 0.0, 0.0),
                       elevator=0.0, aileron=0.0):
    """Solve the whole mirrored lattice at one flight state, without the symmetry split.

    This is the plain (both halves as unknowns, nothing linearized) reference for
    :func:`solve_lattice`: its derivatives must be the slopes of these results.

    Parameters
    ----------
    lat : Lattice
    S, b, c : float
        Reference area, span and chord.
    x_ref : float
        Moment reference point [m].
    alpha, beta : float
        Angle of attack and sideslip [deg].
    rates : tuple of float
        Nondimensional stability-axis rates (pb/2V, qc/2V, rb/2V).
    elevator, aileron : float
        Symmetric and antisymmetric elevon deflections [deg] (right trailing edge
        down positive). The normals are rotated exactly about the hinge where they
        meet the freestream; the influence matrix keeps the undeflected normals, as
        in AVL (its small-deflection model).

    Returns
    -------
    dict
        CL, CD_near, CY, Cm and the rolling and yawing moments Cl, Cn (stability
        axes) and Cl_body, Cn_body.
    """
    ns, nc = lat.shape
    n = ns * nc
    mirror = np.array([1.0, -1.0, 1.0])
    rv1 = lat.rv1.reshape(n, 3)
    rv2 = lat.rv2.reshape(n, 3)
    frac = lat.deflected.reshape(n)
    h = lat.hinge_axis
    nrm = lat.normal.reshape(n, 3)
    de, da = elevator * _DEG, aileron * _DEG
    n_right = _rotate(nrm, h, frac * (de + da))
    n_left = _rotate(nrm, h, frac * (de - da)) * mirror  # mirror of the right's rotation
    # left half: mirror images with the bound leg reversed
    a_pts = np.concatenate([rv1, rv2 * mirror])
    b_pts = np.concatenate([rv2, rv1 * mirror])
    rc = np.concatenate([lat.rc.reshape(n, 3), lat.rc.reshape(n, 3) * mirror])
    rv = np.concatenate([lat.rv.reshape(n, 3), lat.rv.reshape(n, 3) * mirror])
    normal = np.concatenate([n_right, n_left])

    def kernel(points):
        return _horseshoe_w(points[:, 0:1], points[:, 1:2], a_pts[None, :, 0],
                            a_pts[None, :, 1], b_pts[None, :, 0], b_pts[None, :, 1])

    a, bt = alpha * _DEG, beta * _DEG
    ca, sa = np.cos(a), np.sin(a)
    u_inf = np.array([ca * np.cos(bt), -np.sin(bt), sa * np.cos(bt)])
    p_s, q_hat, r_s = rates
    p_b = (p_s * ca - r_s * sa) * 2.0 / b
    r_b = (p_s * sa + r_s * ca) * 2.0 / b
    omega_g = np.array([-p_b, q_hat * 2.0 / c, -r_b])
    r_ref = np.array([x_ref, 0.0, 0.0])

    def freestream(points):
        return u_inf[None, :] + _rotation_velocity(omega_g, points, r_ref)

    # AVL's control model: the deflected normals meet the freestream, the AIC keeps
    # the undeflected ones
    undeflected = np.concatenate([nrm, nrm * mirror])
    aic = undeflected[:, 2:3] * kernel(rc)
    gamma = np.linalg.solve(aic, -np.sum(normal * freestream(rc), axis=1))
    vel = freestream(rv)
    vel[:, 2] += kernel(rv) @ gamma
    force = _kj_force(gamma, vel, b_pts - a_pts)
    cf = force.sum(axis=0) / (0.5 * S)
    cm = _cross(rv - r_ref, force).sum(axis=0) / (0.5 * S)
    cl_b, cn_b = -cm[0] / b, -cm[2] / b
    return {
        "CL": -cf[0] * sa + cf[2] * ca,
        "CD_near": cf[0] * ca + cf[2] * sa,
        "CY": cf[1],
        "Cm": cm[1] / c,
        "Cl": cl_b * ca + cn_b * sa,
        "Cn": cn_b * ca - cl_b * sa,
        "Cl_body": cl_b,
        "Cn_body": cn_b,
    }
