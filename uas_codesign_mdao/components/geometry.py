"""GeometryComp: planform reference quantities; LatticeMeshComp: the lattice, for inspection."""

import openmdao.api as om

from ..aero.geometry import build_lattice, planform_properties
from ._options import add_design_inputs, declare_planform_options, design_values, planform_options


class GeometryComp(om.ExplicitComponent):
    """Planform reference quantities of the tailless BWB from the four design variables.

    Inputs
    ------
    taper [-], sweep_le [deg], twist_tip [deg], control_fraction [-]

    Outputs
    -------
    S : m**2, b : m, AR : -, MAC : m, x_le_mac : m, x_centroid : m
        Reference quantities of the whole planform (S and the elevon centroid feed the
        flat-model coefficients; x_le_mac and x_centroid are reported).
    elevon_area : m**2, elevon_x_centroid : m, elevon_y_centroid : m
        One elevon's area and centroid.

    The lattice itself is not an output here: :class:`VortexLatticeComp` builds it from
    the same four design variables (its complex step then runs over five inputs, not
    thousands of mesh coordinates), and :class:`LatticeMeshComp` outputs it for
    inspection. Partials by complex step. Design values up to ``BOUND_TOLERANCE``
    (1e-4) of their range past a bound are accepted, for finite-difference steps off a
    bound (the other outputs are continued smoothly).
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)

    def setup(self):
        """Declare inputs, outputs and partials."""
        opts = planform_options(self.options)
        add_design_inputs(self)
        self.add_output("S", val=0.2364, units="m**2", desc="planform area")
        self.add_output("b", val=opts.span, units="m", desc="span")
        self.add_output("AR", val=4.23, desc="aspect ratio b^2/S")
        self.add_output("MAC", val=0.248, units="m", desc="mean aerodynamic chord")
        self.add_output("x_le_mac", val=0.08, units="m", desc="x of the MAC's leading edge")
        self.add_output("x_centroid", val=0.22, units="m", desc="x of the area centroid")
        self.add_output("elevon_area", val=0.0138, units="m**2", desc="area of one elevon")
        self.add_output("elevon_x_centroid", val=0.37, units="m",
                        desc="x of the right elevon's centroid")
        self.add_output("elevon_y_centroid", val=0.35, units="m",
                        desc="y of the right elevon's centroid")
        planform = ["taper", "sweep_le"]
        for name, wrt in {
            "S": ["taper"], "AR": ["taper"], "MAC": ["taper"],
            "x_le_mac": planform, "x_centroid": planform,
            "elevon_area": ["taper", "control_fraction"],
            "elevon_x_centroid": ["taper", "sweep_le", "control_fraction"],
            "elevon_y_centroid": ["taper", "control_fraction"],
        }.items():
            self.declare_partials(name, wrt, method="cs")

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        opts = planform_options(self.options)
        taper, sweep, twist, fc = design_values(self, inputs)
        geo = planform_properties(taper, sweep, fc, opts)
        outputs["S"] = geo.S
        outputs["b"] = geo.b
        outputs["AR"] = geo.AR
        outputs["MAC"] = geo.mac
        outputs["x_le_mac"] = geo.x_le_mac
        outputs["x_centroid"] = geo.x_centroid
        outputs["elevon_area"] = geo.elevon_area
        outputs["elevon_x_centroid"] = geo.elevon_x_centroid
        outputs["elevon_y_centroid"] = geo.elevon_y_centroid


class LatticeMeshComp(om.ExplicitComponent):
    """The vortex lattice of the design, as :class:`VortexLatticeComp` builds it.

    Post-processing (plots, export, inspection): nothing in the co-design consumes it,
    so :class:`AeroGroup` adds it only with ``lattice_outputs=True``.

    Inputs
    ------
    taper [-], sweep_le [deg], twist_tip [deg], control_fraction [-]

    Outputs
    -------
    mesh[nc+1, ns+1, 3] : m
        Panel corners of the right semispan (AVL axes: x aft, y right, z up).
    elevon_mask[ns, nc] : -
        Fraction of each panel that belongs to the elevon (0..1; the hinge and the
        elevon's inboard edge cut panels).

    Partials by complex step (the lattice topology is fixed, so both are continuous in
    the design variables). Past a bound within the tolerance the elevon mask stays on
    the outer wing (control fraction clipped to [0, 1]); where the elevon's edge lies
    on a strip edge (control fraction 0 and 1 among others) the mask's derivative is
    the one for increasing control fraction, as a forward difference sees it.
    """

    def initialize(self):
        """Declare the options."""
        declare_planform_options(self.options)

    def setup(self):
        """Declare inputs, outputs and partials."""
        opts = planform_options(self.options)
        nc, ns = opts.num_chordwise, opts.num_spanwise
        add_design_inputs(self)
        self.add_output("mesh", shape=(nc + 1, ns + 1, 3), units="m",
                        desc="panel corners of the right semispan")
        self.add_output("elevon_mask", shape=(ns, nc),
                        desc="fraction of each right-half panel on the elevon")
        self.declare_partials("mesh", ["taper", "sweep_le"], method="cs")
        self.declare_partials("elevon_mask", ["control_fraction"], method="cs")

    def compute(self, inputs, outputs):
        """Compute the outputs."""
        lat = build_lattice(*design_values(self, inputs), planform_options(self.options))
        outputs["mesh"] = lat.mesh
        outputs["elevon_mask"] = lat.deflected
