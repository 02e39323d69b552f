"""One design's aerodynamic analysis at the cruise point (our lattice or real AVL)."""

from .designs import DEFAULT_X_CG
from .geometry import PlanformOptions
from .vlm import solve_vlm

BACKENDS = ("builtin", "avl")


def analyze_design(taper, sweep_le, twist_tip, control_fraction, num_chordwise=12,
                   num_spanwise=40, backend="builtin", alpha=6.0, x_cg=DEFAULT_X_CG,
                   **options):
    """Aerodynamic analysis of one design at the cruise point (alpha 6 deg).

    Parameters
    ----------
    taper : float
        Taper ratio [-], in [0.05, 1].
    sweep_le : float
        Leading-edge sweep [deg], in [0, 45].
    twist_tip : float
        Tip twist [deg], in [-5, 5] (down to -10 accepted with a warning).
    control_fraction : float
        Elevon fraction of the outer wing span [-], in [0, 1].

        Every range is widened by :data:`BOUND_TOLERANCE` (1e-4) of its width
        (finite-difference steps off a bound).
    num_chordwise : int
        Chordwise vortices per strip.
    num_spanwise : int
        Strips per semispan.
    backend : {'builtin', 'avl'}
        Our vortex lattice, or real AVL through optvl (extra ``avl``).
    alpha : float
        Angle of attack [deg].
    x_cg : float
        Centre of gravity aft of the root leading edge [m]: every moment (Cm, its
        derivatives, x_np, static_margin, the lateral moments) is about it.
    **options
        Further :class:`PlanformOptions` fields (``c_root``, ``body_width``, ``span``,
        ``hinge``, ``twist_law``).

    Returns
    -------
    dict
        The quantities of :data:`VLM_OUTPUTS` (CL, CL_alpha, CDi, e, Cm, Cm_alpha,
        x_np, static_margin, Cn_beta, Cl_beta, CL_de, Cm_de, Cl_da, Cn_da, ...;
        derivatives per radian) and the reference values S, b, AR, mac, x_le_mac.
    """
    if backend not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}; got {backend!r}")
    unknown = set(options) - set(PlanformOptions.__dataclass_fields__)
    if unknown:
        raise TypeError(
            f"unknown option(s) {sorted(unknown)}; allowed: "
            f"{sorted(PlanformOptions.__dataclass_fields__)}")
    opts = PlanformOptions(num_chordwise=num_chordwise, num_spanwise=num_spanwise,
                           x_cg=x_cg, **options)
    if backend == "avl":
        from .avl_backend import solve_avl

        return solve_avl(taper, sweep_le, twist_tip, control_fraction, alpha=alpha,
                         options=opts)
    out = solve_vlm(taper, sweep_le, twist_tip, control_fraction, alpha=alpha, options=opts)
    return {k: float(v.real) if isinstance(v, complex) else float(v) for k, v in out.items()}
