"""The paper's four named designs (section IV.B default and Table I designs 1-3), and its CG.

Values as printed in the paper; J1, J2 are the paper's published objectives (its
units "kNt" and "t" cannot be reconciled with the model, docs/departures.md section 13).
"""

#: The CG rule: the centre of gravity 0.13 m aft of the root leading edge for every
#: design [m]. The default of every ``x_cg`` (the OpenMDAO input of the aero chain,
#: ``analyze_design``); the AVL reference data and the paper calibration are at it.
DEFAULT_X_CG = 0.13

NAMED_DESIGNS = {
    "default": dict(taper=0.470, sweep_le=37.499, twist_tip=-4.500, control_fraction=0.700),
    "design1": dict(taper=0.203, sweep_le=41.765, twist_tip=0.225, control_fraction=1.000),
    "design2": dict(taper=0.157, sweep_le=42.723, twist_tip=-0.595, control_fraction=1.000),
    "design3": dict(taper=0.167, sweep_le=45.000, twist_tip=-6.083, control_fraction=1.000),
}

#: The paper's Table I objectives (J1 "kNt", J2 "t"), for reference only.
PAPER_TABLE1_OBJECTIVES = {
    "default": (21.917, 25.262),
    "design1": (17.557, 23.044),
    "design2": (18.211, 22.986),
    "design3": (18.239, 22.852),
}
