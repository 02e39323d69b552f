"""Options and inputs shared by the aerodynamic components.

The fixed planform and lattice parameters are options; the design variables and the
centre of gravity ``x_cg`` are inputs (the CG is one quantity the whole chain follows,
so that a user can set, connect or optimize it).
"""

import dataclasses

import numpy as np

from .. import _om_compat as compat
from ..aero.designs import DEFAULT_X_CG
from ..aero.geometry import BOUND_TOLERANCE, TWIST_LAWS, PlanformOptions, check_design

_DEFAULTS = PlanformOptions()
#: PlanformOptions fields that are component options (the CG is an input instead)
PLANFORM_FIELDS = tuple(name for name in PlanformOptions.__dataclass_fields__ if name != "x_cg")
DESIGN_NAMES = ("taper", "sweep_le", "twist_tip", "control_fraction")


def _cg_is_an_input(name, value):
    if value is not None:
        raise ValueError(
            f"x_cg is an input [m] of the aero components (default {DEFAULT_X_CG}), not an "
            f"option: set it with prob.set_val('x_cg', {value!r}) or connect it; got option "
            f"x_cg={value!r}")


def declare_planform_options(options):
    """Declare the fixed planform and lattice parameters on an OptionsDictionary."""
    options.declare("c_root", default=_DEFAULTS.c_root, types=float, lower=1e-6,
                    desc="root chord of the body and of the outer wing [m]")
    options.declare("body_width", default=_DEFAULTS.body_width, types=float, lower=1e-6,
                    desc="width of the lifting centre body [m]")
    options.declare("span", default=_DEFAULTS.span, types=float, lower=1e-6,
                    desc="total span [m]")
    # the former option: refused with a pointer to the input (one CG, never two)
    options.declare("x_cg", default=None, allow_none=True, check_valid=_cg_is_an_input,
                    desc="removed: the centre of gravity is the input 'x_cg' [m]")
    options.declare("hinge", default=_DEFAULTS.hinge, types=float, lower=0.0, upper=1.0,
                    desc="elevon hinge line as a fraction of the local chord [-]")
    options.declare("twist_law", default=_DEFAULTS.twist_law, values=TWIST_LAWS,
                    desc="'avl': AVL's two-section loft of the tip incidence (the paper's "
                         "tool); 'linear': incidence linear in y")
    options.declare("num_chordwise", default=_DEFAULTS.num_chordwise, types=int, lower=1,
                    upper=400, desc="chordwise vortices per strip")
    options.declare("num_spanwise", default=_DEFAULTS.num_spanwise, types=int, lower=4,
                    upper=400, desc="strips per semispan (body and outer wing)")


def planform_options(options, x_cg=DEFAULT_X_CG):
    """The :class:`PlanformOptions` of a component's options, about the CG ``x_cg``."""
    return PlanformOptions(x_cg=x_cg, **{name: options[name] for name in PLANFORM_FIELDS})


def with_cg(opts, x_cg):
    """``opts`` with the moment reference point at ``x_cg`` (complex-step values kept)."""
    return dataclasses.replace(opts, x_cg=_real_if_exact(x_cg))


def pass_planform_options(options):
    """Keyword arguments to hand the planform options on to a subsystem."""
    return {name: options[name] for name in PLANFORM_FIELDS}


def add_design_inputs(comp):
    """The four design variables, in the paper's units (angles in degrees)."""
    comp.add_input("taper", val=0.47, desc="taper ratio, tip chord / root chord")
    comp.add_input("sweep_le", val=37.499, units="deg", desc="leading-edge sweep of the wing")
    comp.add_input("twist_tip", val=-4.5, units="deg", desc="tip twist (incidence)")
    comp.add_input("control_fraction", val=0.7,
                   desc="fraction of the outer-wing span covered by the elevon, from the tip")


def add_cg_input(comp):
    """The centre of gravity, the moment reference point of every output [m]."""
    comp.add_input("x_cg", val=DEFAULT_X_CG, units="m",
                   desc="centre of gravity aft of the root leading edge (moment reference)")


def _real_if_exact(value):
    # a complex step on another input leaves this one with a zero imaginary part: real
    # arithmetic then gives the same numbers faster (the lattice stays real when only
    # x_cg is stepped)
    if np.iscomplexobj(value) and np.imag(value) == 0.0:
        return np.real(value)
    return value


def design_values(comp, inputs):
    """The four design values as scalars (complex-step values kept), validated.

    Values up to ``BOUND_TOLERANCE`` (1e-4) of the range past a bound are accepted
    (:func:`~uas_codesign_mdao.aero.geometry.check_design`); further out the error
    names the variable and its range.
    """
    values = tuple(_real_if_exact(inputs[name][0]) for name in DESIGN_NAMES)
    try:
        check_design(*values)
    except ValueError as exc:
        if not comp.under_finite_difference:
            raise
        # the model is put back only where _om_compat's restore is on (opt-in)
        after = ("the model keeps the design it had before the step" if compat.restoring()
                 else "OpenMDAO leaves the stepped value in the model: run inside "
                      "uas_codesign_mdao.api.restoring_failed_steps() to keep the design")
        raise ValueError(
            f"{exc} (a finite-difference step past the bound by more than {BOUND_TOLERANCE:g} "
            f"of the range: use a smaller step, or form='backward' at an upper bound; "
            f"{after})") from None
    return values
