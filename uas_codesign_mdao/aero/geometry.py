"""Planform and vortex lattice of the tailless blended-wing-body UAS.

Pure numpy, no OpenMDAO. Conventions (``docs/modelling.md`` section 1, measured
against AVL): one mirrored flat-plate lifting surface in AVL geometry axes (x aft,
y right, z up). The centre body ``|y| <= body_width/2`` has the root chord with
its leading edge at x = 0; the outer wing runs from the body edge to the tip with
a linear chord from ``c_root`` to ``taper * c_root`` and a straight leading edge
swept by ``sweep_le``. The tip incidence is ``twist_tip`` (root and body 0), lofted
the way AVL lofts two sections (``c sin(a)`` and ``c cos(a)`` linear in y) or, as
an option, linearly in angle. The elevon covers the outboard fraction
``control_fraction`` of the outer wing behind the hinge line.

The lattice has a fixed topology for every design, so every output is a
continuous, complex-step differentiable function of the design variables:

* chordwise, AVL's cosine layout (``CSPACER``) with vortices and control points at
  AVL's cosine angles; the hinge cuts one chordwise element, which counts as
  deflected in proportion to the chord behind the hinge (AVL's ``DCONTROL``);
* spanwise, AVL's cosine layout (``SPACER``) on the body and on the outer wing
  separately; the strip cut by the elevon's inboard edge counts as deflected in
  proportion to the span it covers (the same rule, applied spanwise).

Every function here accepts complex design values (complex-step derivatives).
"""

import warnings
from dataclasses import dataclass, field

import numpy as np

from .designs import DEFAULT_X_CG

#: Allowed ranges of the design variables (paper section IV.B). The tip twist has a
#: hard range wider than the paper's box, because the paper's own Table I design 3
#: has -6.083 deg; values between the soft and the hard limit warn.
DESIGN_BOUNDS = {
    "taper": (0.05, 1.0),
    "sweep_le": (0.0, 45.0),
    "twist_tip": (-5.0, 5.0),
    "control_fraction": (0.0, 1.0),
}
DESIGN_HARD_BOUNDS = {
    "taper": (0.05, 1.0),
    "sweep_le": (0.0, 45.0),
    "twist_tip": (-10.0, 10.0),
    "control_fraction": (0.0, 1.0),
}
DESIGN_UNITS = {"taper": None, "sweep_le": "deg", "twist_tip": "deg", "control_fraction": None}
#: Values up to this fraction of a range past either of its ends are accepted (no error,
#: no warning), so that a finite-difference step off a design variable sitting on its
#: bound (OpenMDAO steps 1e-6 by default) evaluates: 9.5e-5 in taper, 4.5e-3 deg in
#: sweep, 2e-3 deg in twist (1e-3 deg for the warning), 1e-4 in control fraction.
#: The geometry is continued smoothly past the bound, except that the lattice's
#: elevon never leaves the outer wing (control fraction clipped to [0, 1] there).
BOUND_TOLERANCE = 1e-4

TWIST_LAWS = ("avl", "linear")
_DEG = np.pi / 180.0  # np.deg2rad rejects complex-step values


class DesignOutOfBoundsWarning(UserWarning):
    """A design value lies outside the paper's box but inside the accepted range."""


@dataclass(frozen=True)
class PlanformOptions:
    """Fixed parameters of the planform and its lattice.

    Attributes
    ----------
    c_root : float
        Root chord of the body and of the outer wing at the body edge [m].
    body_width : float
        Width of the centre body [m].
    span : float
        Total span [m].
    x_cg : float
        Moment reference point (the centre of gravity) aft of the root leading edge
        [m] of the analyses here (default: the CG rule, ``DEFAULT_X_CG``). The
        OpenMDAO components take the CG as their input ``x_cg`` instead.
    hinge : float
        Elevon hinge line as a fraction of the local chord [-].
    twist_law : str
        ``'avl'`` (AVL's two-section loft) or ``'linear'`` (angle linear in y).
    num_chordwise : int
        Chordwise vortices per strip.
    num_spanwise : int
        Strips per semispan (body and outer wing together).
    """

    c_root: float = 0.3
    body_width: float = 0.2
    span: float = 1.0
    x_cg: float = DEFAULT_X_CG
    hinge: float = 0.75
    twist_law: str = "avl"
    num_chordwise: int = 12
    num_spanwise: int = 40

    def __post_init__(self):
        for name in ("c_root", "body_width", "span"):
            _check_finite_positive(name, getattr(self, name))
        if not self.body_width < self.span:
            raise ValueError(
                f"body_width must be smaller than span; got body_width={self.body_width}, "
                f"span={self.span}"
            )
        if not np.isfinite(self.x_cg):
            raise ValueError(f"x_cg must be a finite number [m]; got {float(np.real(self.x_cg))!r}")
        if not (0.0 < self.hinge < 1.0):
            raise ValueError(f"hinge must lie in (0, 1) (fraction of chord); got {self.hinge!r}")
        if self.twist_law not in TWIST_LAWS:
            raise ValueError(f"twist_law must be one of {TWIST_LAWS}; got {self.twist_law!r}")
        for name, low in (("num_chordwise", 1), ("num_spanwise", 4)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}; got {value!r}")
            if value > 400:
                raise ValueError(f"{name} must be <= 400; got {value!r}")

    @property
    def semispan(self):
        """Half the span [m]."""
        return 0.5 * self.span

    @property
    def body_half_width(self):
        """Half the body width: y of the body edge [m]."""
        return 0.5 * self.body_width

    @property
    def num_body_strips(self):
        """Strips on the body half: its share of the semispan, at least one."""
        n = self.num_spanwise
        share = self.body_half_width / self.semispan
        return int(min(max(1, round(n * share)), n - 2))


def _check_finite_positive(name, value):
    if not (np.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite positive number; got {value!r}")


def _within(value, low, high):
    """True when value lies in [low, high] widened by BOUND_TOLERANCE of the range."""
    tol = BOUND_TOLERANCE * (high - low)
    return low - tol <= value <= high + tol


def check_design(taper, sweep_le, twist_tip, control_fraction):
    """Validate design values, raising a ValueError that names the variable and its range.

    A value up to :data:`BOUND_TOLERANCE` of the range past a bound is accepted
    as it is (for finite-difference steps off a bound); values between the
    paper's box and the accepted range (tip twist only) give a
    :class:`DesignOutOfBoundsWarning`.

    Returns
    -------
    tuple
        The four values, unchanged (complex values keep their imaginary part).
    """
    values = {
        "taper": taper,
        "sweep_le": sweep_le,
        "twist_tip": twist_tip,
        "control_fraction": control_fraction,
    }
    for name, value in values.items():
        arr = np.asarray(value)
        if arr.ndim != 0 and arr.size != 1:
            raise ValueError(f"{name} must be a scalar; got shape {arr.shape}")
        real = float(np.real(arr.reshape(())))
        low, high = DESIGN_HARD_BOUNDS[name]
        soft_low, soft_high = DESIGN_BOUNDS[name]
        unit = f" {DESIGN_UNITS[name]}" if DESIGN_UNITS[name] else ""
        if not np.isfinite(real) or not _within(real, low, high):
            allowed = f"[{soft_low}, {soft_high}]{unit}"
            if (low, high) != (soft_low, soft_high):
                allowed += f" (accepted with a warning down to [{low}, {high}]{unit})"
            raise ValueError(f"{name} must lie in {allowed}; got {real!r}")
        if not _within(real, soft_low, soft_high):
            warnings.warn(
                f"{name} = {real} lies outside the paper's range [{soft_low}, {soft_high}]"
                f"{unit}; accepted, as the paper's Table I does",
                DesignOutOfBoundsWarning,
                stacklevel=3,
            )
    return taper, sweep_le, twist_tip, control_fraction


# --------------------------------------------------------------------------- spacing
def avl_spanwise_spacing(n):
    """AVL's ``SPACER`` cosine spacing for ``n`` strips on [0, 1].

    Returns
    -------
    edges : ndarray, shape (n + 1,)
        Strip edges.
    centres : ndarray, shape (n,)
        Control-point stations: the middle of each strip in cosine angle.
    """
    theta = np.pi * np.arange(2 * n + 1) / (2 * n)
    f = 0.5 * (1.0 - np.cos(theta))
    return f[0::2], f[1::2]


def avl_chordwise_spacing(n):
    """AVL's ``CSPACER`` cosine spacing (CLAF = 1) for ``n`` chordwise elements.

    Returns
    -------
    edges, vortex, control : ndarray
        Element leading edges (n + 1, with 0 and 1 at the ends), bound-vortex and
        control-point chord fractions (n each).
    """
    dth = np.pi / (4 * n + 2)
    i = np.arange(1, n + 1)
    edges = np.empty(n + 1)
    edges[:n] = 0.5 * (1.0 - np.cos((4 * i - 3) * dth))
    edges[0] = 0.0
    edges[n] = 1.0
    vortex = 0.5 * (1.0 - np.cos((4 * i - 2) * dth))
    control = 0.5 * (1.0 - np.cos(4 * i * dth))
    return edges, vortex, control


# --------------------------------------------------------------------------- lattice
@dataclass
class Lattice:
    """Right-semispan vortex lattice (the left half is its mirror image).

    Arrays are indexed ``[strip, chordwise]`` and flattened strip-major where a
    panel index is needed. Lengths in m, angles in rad.

    Attributes
    ----------
    y_edges : ndarray (ns + 1,)
        Strip edges.
    y_cp : ndarray (ns,)
        Control-point stations of the strips.
    x_le_edges, chord_edges : ndarray (ns + 1,)
        Leading edge and chord at the strip edges.
    x_le_cp, chord_cp : ndarray (ns,)
        Leading edge and chord at the control-point stations.
    incidence : ndarray (ns,)
        Strip incidence [rad].
    rv1, rv2 : ndarray (ns, nc, 3)
        Bound-leg end points (inboard, outboard).
    rv : ndarray (ns, nc, 3)
        Force point on the bound leg at the control-point station.
    rc : ndarray (ns, nc, 3)
        Control points.
    normal : ndarray (ns, nc, 3)
        Unit normals at the control points (incidence included).
    hinge_axis : ndarray (3,)
        Unit vector of the right elevon's hinge line, pointing outboard.
    deflected : ndarray (ns, nc)
        Fraction of each element that belongs to the elevon (0..1).
    mesh : ndarray (nc + 1, ns + 1, 3)
        Panel corner points of the right semispan (for plots and users).
    """

    y_edges: np.ndarray
    y_cp: np.ndarray
    x_le_edges: np.ndarray
    chord_edges: np.ndarray
    x_le_cp: np.ndarray
    chord_cp: np.ndarray
    incidence: np.ndarray
    rv1: np.ndarray
    rv2: np.ndarray
    rv: np.ndarray
    rc: np.ndarray
    normal: np.ndarray
    hinge_axis: np.ndarray
    deflected: np.ndarray
    mesh: np.ndarray
    options: PlanformOptions = field(repr=False, default=None)

    @property
    def shape(self):
        """(strips, chordwise vortices)."""
        return self.deflected.shape


@dataclass
class Planform:
    """Reference quantities of the whole (both halves) planform.

    Attributes
    ----------
    S, b, AR, mac, x_le_mac : float
        Planform area [m^2], span [m], aspect ratio, mean aerodynamic chord
        ``(2/S) int c^2 dy`` [m] and the x of its leading edge, ``int x_le c^2 dy /
        int c^2 dy`` [m] (the weighting of the AVL reference data).
    x_centroid : float
        x of the planform's area centroid [m].
    elevon_area : float
        Area of one elevon [m^2].
    elevon_x_centroid, elevon_y_centroid : float
        Centroid of the right elevon [m].
    elevon_y_inboard : float
        y of the elevon's inboard edge [m].
    """

    S: complex
    b: float
    AR: complex
    mac: complex
    x_le_mac: complex
    x_centroid: complex
    elevon_area: complex
    elevon_x_centroid: complex
    elevon_y_centroid: complex
    elevon_y_inboard: complex


def _tan_deg(angle):
    return np.tan(angle * _DEG)


def _section_law(y, taper, sweep_le, opts):
    """Leading edge and chord at stations y on the right semispan."""
    c_tip = taper * opts.c_root
    yb = opts.body_half_width
    w = opts.semispan - yb
    f = np.where(y <= yb, 0.0, (y - yb) / w)
    chord = opts.c_root + (c_tip - opts.c_root) * f
    x_le = f * w * _tan_deg(sweep_le)
    return x_le, chord, f


def _incidence(f, taper, twist_tip, opts):
    """Strip incidence [rad] at outer-wing fraction f (0 on the body)."""
    gamma = twist_tip * _DEG
    if opts.twist_law == "linear":
        return f * gamma
    c_tip = taper * opts.c_root
    # AVL lofts c*sin(a) and c*cos(a) linearly between sections (makesurf), not a;
    # atan of the ratio is complex-step safe where atan2 is not (c*cos(a) > 0 here).
    chsin = f * c_tip * np.sin(gamma)
    chcos = (1.0 - f) * opts.c_root + f * c_tip * np.cos(gamma)
    return np.arctan(chsin / chcos)


def _spanwise_layout(opts):
    nb = opts.num_body_strips
    nw = opts.num_spanwise - nb
    yb = opts.body_half_width
    eb, cb = avl_spanwise_spacing(nb)
    ew, cw = avl_spanwise_spacing(nw)
    edges = np.concatenate([yb * eb, yb + (opts.semispan - yb) * ew[1:]])
    centres = np.concatenate([yb * cb, yb + (opts.semispan - yb) * cw])
    return edges, centres


def build_lattice(taper, sweep_le, twist_tip, control_fraction, options=None):
    """Build the right-semispan lattice of one design.

    Parameters
    ----------
    taper : float
        Tip chord over root chord [-].
    sweep_le : float
        Leading-edge sweep of the outer wing [deg].
    twist_tip : float
        Tip incidence [deg] (root 0).
    control_fraction : float
        Spanwise fraction of the outer wing covered by the elevon, from the tip [-].
    options : PlanformOptions, optional
        Fixed parameters; defaults if omitted.

    Returns
    -------
    Lattice
    """
    opts = options or PlanformOptions()
    check_design(taper, sweep_le, twist_tip, control_fraction)
    y_edges, y_cp = _spanwise_layout(opts)
    xle_e, ch_e, _ = _section_law(y_edges, taper, sweep_le, opts)
    xle_c, ch_c, f_c = _section_law(y_cp, taper, sweep_le, opts)
    inc = _incidence(f_c, taper, twist_tip, opts)

    # elevon: the span fraction of each strip outboard of the elevon's inboard edge,
    # on the outer wing only (past control_fraction = 1 it stays the whole outer wing)
    yb = opts.body_half_width
    y_in = opts.semispan - control_fraction * (opts.semispan - yb)
    # on the upper bound the derivative is the one into the feasible side (decreasing)
    on_upper = np.real(control_fraction) >= DESIGN_BOUNDS["control_fraction"][1]
    span_frac = _ramp((y_edges[1:] - y_in) / np.diff(y_edges), decreasing=on_upper)
    span_frac = np.where(np.arange(span_frac.size) < opts.num_body_strips, 0.0 * span_frac,
                         span_frac)
    c_tip = taper * opts.c_root
    w = opts.semispan - yb
    hx = w * _tan_deg(sweep_le) + opts.hinge * (c_tip - opts.c_root)
    hinge_axis = np.array([hx, w, 0.0 * hx])
    return make_lattice(y_edges, y_cp, xle_e, ch_e, xle_c, ch_c, inc, opts.num_chordwise,
                        hinge=opts.hinge, span_deflected=span_frac, hinge_axis=hinge_axis,
                        options=opts)


def make_lattice(y_edges, y_cp, x_le_edges, chord_edges, x_le_cp, chord_cp, incidence,
                 num_chordwise, hinge=0.75, span_deflected=None, hinge_axis=(0.0, 1.0, 0.0),
                 options=None):
    """Right-semispan lattice of any planar planform given strip by strip.

    The planform between strip edges must be straight-tapered (leading edge and chord
    linear in y), as between AVL sections. Used by :func:`build_lattice` and for
    analytic checks (for example elliptic wings).

    Parameters
    ----------
    y_edges : ndarray (ns + 1,)
        Strip edges from the root (y = 0) to the tip.
    y_cp : ndarray (ns,)
        Control-point station of each strip.
    x_le_edges, chord_edges : ndarray (ns + 1,)
        Leading edge and chord at the edges.
    x_le_cp, chord_cp : ndarray (ns,)
        Leading edge and chord at the control-point stations.
    incidence : ndarray (ns,)
        Strip incidence [rad].
    num_chordwise : int
        Chordwise vortices (AVL cosine spacing).
    hinge : float
        Control-surface hinge as a chord fraction.
    span_deflected : ndarray (ns,), optional
        Span fraction of each strip on the control surface (default none).
    hinge_axis : array_like (3,)
        Hinge-line direction (normalized here), pointing outboard.

    Returns
    -------
    Lattice
    """
    nc = num_chordwise
    xe, xv, xc = avl_chordwise_spacing(nc)
    ns = y_cp.size
    dtype = np.result_type(x_le_edges, chord_edges, x_le_cp, incidence, float)
    zeros = np.zeros((ns, nc), dtype=dtype)

    def points(x_le, chord, y, frac):
        return np.stack([x_le[:, None] + frac[None, :] * chord[:, None], zeros + y[:, None],
                         zeros], axis=-1)

    rv1 = points(x_le_edges[:-1], chord_edges[:-1], y_edges[:-1], xv)
    rv2 = points(x_le_edges[1:], chord_edges[1:], y_edges[1:], xv)
    rv = points(x_le_cp, chord_cp, y_cp, xv)
    rc = points(x_le_cp, chord_cp, y_cp, xc)

    # Normal = chord line rotated by the incidence, crossed with the (swept) bound leg
    # (AVL's ENCALC); the chord line tilts in the x-z plane (strip normal is +z).
    eb = rv2 - rv1
    eb = eb / np.sqrt(np.sum(eb * eb, axis=-1, keepdims=True))
    ec = np.stack([np.cos(incidence), 0.0 * incidence, -np.sin(incidence)], axis=-1)
    ec = np.broadcast_to(ec[:, None, :], eb.shape)
    normal = np.stack([ec[..., 1] * eb[..., 2] - ec[..., 2] * eb[..., 1],
                       ec[..., 2] * eb[..., 0] - ec[..., 0] * eb[..., 2],
                       ec[..., 0] * eb[..., 1] - ec[..., 1] * eb[..., 0]], axis=-1)
    normal = normal / np.sqrt(np.sum(normal * normal, axis=-1, keepdims=True))

    # Control surface: the chord fraction of each element behind the hinge (AVL's
    # DCONTROL) times the strip's span fraction on the surface.
    chord_frac = 1.0 - np.clip((hinge - xe[:-1]) / np.diff(xe), 0.0, 1.0)
    if span_deflected is None:
        span_deflected = np.zeros(ns)
    deflected = span_deflected[:, None] * chord_frac[None, :]
    h = np.asarray(hinge_axis)
    h = h / np.sqrt(np.sum(h * h))

    mesh = np.empty((nc + 1, ns + 1, 3), dtype=dtype)
    mesh[:, :, 0] = x_le_edges[None, :] + xe[:, None] * chord_edges[None, :]
    mesh[:, :, 1] = y_edges[None, :]
    mesh[:, :, 2] = 0.0
    return Lattice(
        y_edges=y_edges, y_cp=y_cp, x_le_edges=x_le_edges, chord_edges=chord_edges,
        x_le_cp=x_le_cp, chord_cp=chord_cp, incidence=incidence, rv1=rv1, rv2=rv2, rv=rv,
        rc=rc, normal=normal, hinge_axis=h, deflected=deflected, mesh=mesh, options=options,
    )


def _ramp(t, decreasing=False):
    """Clip t to [0, 1] by its real part, keeping complex-step derivatives.

    Where the elevon's edge lies on a strip edge (always at control_fraction 0 and 1),
    one strip has t = 1 and the next t = 0, and the derivative depends on the side. By
    default it is the one for increasing control_fraction (t = 0 rising, t = 1 flat);
    ``decreasing`` gives the other side (t = 1 rising, t = 0 flat). The lattice takes
    the side into the feasible range: increasing, but decreasing on the upper bound.
    """
    tr = np.real(t)
    if decreasing:
        # the edge computed on the bound lands a rounding error either side of 1: the
        # value is 1 there (as past the bound), the derivative the rising side's
        return np.where(tr <= 0.0, 0.0 * t, np.where(
            tr > 1.0 + 1e-9, 0.0 * t + 1.0, np.where(tr > 1.0, t - (tr - 1.0), t)))
    return np.where(tr < 0.0, 0.0 * t, np.where(tr >= 1.0, 0.0 * t + 1.0, t))


def planform_properties(taper, sweep_le, control_fraction, options=None):
    """Exact reference quantities of the trapezoidal planform (both halves).

    Returns
    -------
    Planform
    """
    opts = options or PlanformOptions()
    cr = opts.c_root
    ct = taper * cr
    yb = opts.body_half_width
    w = opts.semispan - yb
    t = _tan_deg(sweep_le)
    # Outer panel integrals with eta = (y - yb)/w in [0, 1]: c = cr + (ct - cr) eta,
    # x_le = w t eta.
    a_body = yb * cr
    a_wing = 0.5 * w * (cr + ct)
    S = 2.0 * (a_body + a_wing)
    c2_wing = w * (cr * cr + cr * ct + ct * ct) / 3.0
    mac = 2.0 * (yb * cr * cr + c2_wing) / S
    # int x_le c dy over the outer panel = w * w t * int eta (cr + (ct-cr) eta)
    xc_wing = w * w * t * (cr / 2.0 + (ct - cr) / 3.0)
    # MAC leading edge weighted like the MAC itself (by c^2), as in the AVL reference
    d = ct - cr
    xc2_wing = w * w * t * (cr * cr / 2.0 + 2.0 * cr * d / 3.0 + d * d / 4.0)
    x_le_mac = xc2_wing / (yb * cr * cr + c2_wing)
    # area centroid: int (x_le + c/2) c dy
    xcent_body = yb * cr * cr / 2.0
    xcent_wing = xc_wing + 0.5 * c2_wing
    x_centroid = 2.0 * (xcent_body + xcent_wing) / S

    # Elevon: the outboard fraction f = control_fraction of the outer wing, chord
    # (1 - hinge) c behind the hinge. With s = 1 - eta from the tip, the chord is
    # c = ct - d s; the means over s in [0, f] of c, eta c and c^2 are polynomials
    # in f, so area and centroid are smooth for every f (the centroid tends to the
    # tip's as f -> 0, and is continued past the bounds 0 and 1).
    f = control_fraction
    k = 1.0 - opts.hinge
    mean_c = ct - d * f / 2.0
    mean_eta_c = ct - (ct + d) * f / 2.0 + d * f * f / 3.0
    mean_c2 = ct * ct - ct * d * f + d * d * f * f / 3.0
    area = k * w * f * mean_c
    # x of the elevon strip centroid at eta: x_le + hinge c + k c / 2
    ex = (w * t * mean_eta_c + (opts.hinge + 0.5 * k) * mean_c2) / mean_c
    ey = yb + w * mean_eta_c / mean_c
    return Planform(
        S=S, b=opts.span, AR=opts.span ** 2 / S, mac=mac, x_le_mac=x_le_mac,
        x_centroid=x_centroid, elevon_area=area, elevon_x_centroid=ex, elevon_y_centroid=ey,
        elevon_y_inboard=yb + (1.0 - f) * w,
    )


def planform_outline(taper, sweep_le, control_fraction, options=None):
    """Polygons of the right half planform and its elevon, for drawing.

    Parameters
    ----------
    taper, sweep_le [deg], control_fraction
    options : PlanformOptions, optional

    Returns
    -------
    dict
        ``'outline'`` and ``'elevon'``: arrays (n, 2) of (x aft, y right) [m], closed.
    """
    opts = options or PlanformOptions()
    y = np.array([0.0, opts.body_half_width, opts.semispan])
    x_le, chord, _ = _section_law(y, taper, sweep_le, opts)
    outline = np.array([[x_le[0], y[0]], [x_le[1], y[1]], [x_le[2], y[2]],
                        [x_le[2] + chord[2], y[2]], [x_le[1] + chord[1], y[1]],
                        [x_le[0] + chord[0], y[0]], [x_le[0], y[0]]])
    y_in = float(np.real(planform_properties(taper, sweep_le, control_fraction,
                                             opts).elevon_y_inboard))
    ye = np.array([y_in, opts.semispan])
    xe, ce, _ = _section_law(ye, taper, sweep_le, opts)
    hinge = xe + opts.hinge * ce
    elevon = np.array([[hinge[0], ye[0]], [hinge[1], ye[1]], [xe[1] + ce[1], ye[1]],
                       [xe[0] + ce[0], ye[0]], [hinge[0], ye[0]]])
    return {"outline": np.real(outline), "elevon": np.real(elevon)}
