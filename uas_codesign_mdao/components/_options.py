"""Options shared by the aerodynamic components (the fixed planform parameters)."""

from ..aero.geometry import TWIST_LAWS, PlanformOptions

_DEFAULTS = PlanformOptions()


def declare_planform_options(options):
    """Declare the fixed planform and lattice parameters on an OptionsDictionary."""
    options.declare("c_root", default=_DEFAULTS.c_root, types=float, lower=1e-6,
                    desc="root chord of the body and of the outer wing [m]")
    options.declare("body_width", default=_DEFAULTS.body_width, types=float, lower=1e-6,
                    desc="width of the lifting centre body [m]")
    options.declare("span", default=_DEFAULTS.span, types=float, lower=1e-6,
                    desc="total span [m]")
    options.declare("x_cg", default=_DEFAULTS.x_cg, types=float,
                    desc="reference point (CG) aft of the root leading edge [m]")
    options.declare("hinge", default=_DEFAULTS.hinge, types=float, lower=0.0, upper=1.0,
                    desc="elevon hinge line as a fraction of the local chord [-]")
    options.declare("twist_law", default=_DEFAULTS.twist_law, values=TWIST_LAWS,
                    desc="'avl': AVL's two-section loft of the tip incidence (the paper's "
                         "tool); 'linear': incidence linear in y")
    options.declare("num_chordwise", default=_DEFAULTS.num_chordwise, types=int, lower=1,
                    upper=400, desc="chordwise vortices per strip")
    options.declare("num_spanwise", default=_DEFAULTS.num_spanwise, types=int, lower=4,
                    upper=400, desc="strips per semispan (body and outer wing)")


def planform_options(options):
    """The :class:`PlanformOptions` of a component's options."""
    return PlanformOptions(**{name: options[name]
                              for name in PlanformOptions.__dataclass_fields__})


def pass_planform_options(options):
    """Keyword arguments to hand the planform options on to a subsystem."""
    return {name: options[name] for name in PlanformOptions.__dataclass_fields__}


def add_design_inputs(comp):
    """The four design variables, in the paper's units (angles in degrees)."""
    comp.add_input("taper", val=0.47, desc="taper ratio, tip chord / root chord")
    comp.add_input("sweep_le", val=37.499, units="deg", desc="leading-edge sweep of the wing")
    comp.add_input("twist_tip", val=-4.5, units="deg", desc="tip twist (incidence)")
    comp.add_input("control_fraction", val=0.7,
                   desc="fraction of the outer-wing span covered by the elevon, from the tip")


def design_values(inputs):
    """The four design values as scalars (complex-step values kept)."""
    return tuple(inputs[name][0] for name in ("taper", "sweep_le", "twist_tip",
                                              "control_fraction"))
