"""Shared test helpers: the AVL reference data and DESIGN.md's tolerances."""

import json
import pathlib

import pytest

DATA = pathlib.Path(__file__).parent / "aero" / "data" / "avl_named_designs.json"

#: our output name -> key in the AVL reference json
REFERENCE_KEYS = {
    "CL": "CL", "CL_alpha": "CL_alpha", "CDi": "CDff", "CL_ff": "CLff", "e": "e",
    "Cm": "Cm", "Cm_alpha": "Cm_alpha", "x_np": "x_np", "static_margin": "static_margin",
    "Cn_beta": "Cn_beta", "Cl_beta": "Cl_beta", "CY_beta": "CY_beta",
    "Cn_beta_body": "Cn_beta_body", "Cl_beta_body": "Cl_beta_body", "Cl_p": "Cl_p",
    "Cm_q": "Cm_q", "Cn_r": "Cn_r", "CL_de": "CL_delev", "Cm_de": "Cm_delev",
    "Cl_da": "Cl_dail", "Cn_da": "Cn_dail", "Cl_da_body": "Cl_dail_body",
    "Cn_da_body": "Cn_dail_body",
}


def design_tolerance(name, f_c):
    """DESIGN.md section 3: what a good VLM meets against AVL at equal density.

    Returns (kind, value): 'rel' relative, 'abs' absolute, 'mac' in MAC fractions.
    """
    if name in ("CL", "CL_alpha", "CL_ff"):
        return "rel", 0.02
    if name == "CDi":
        return "rel", 0.03
    if name == "e":
        return "abs", 0.02
    if name == "x_np":
        return "mac", 0.01
    if name in ("Cn_beta", "Cl_beta"):
        return "rel", 0.10
    if name == "Cn_da":
        return "rel", 0.25
    if name in ("CL_de", "Cm_de", "Cl_da"):
        return "rel", 0.15 if f_c < 0.2 else 0.05
    raise KeyError(name)


TOLERANCED = ("CL", "CL_alpha", "CDi", "e", "x_np", "Cn_beta", "Cl_beta", "CL_de", "Cm_de",
              "Cl_da", "Cn_da")


def assert_within_design_tolerance(ours, ref, f_c, mac):
    """Assert every toleranced quantity of ``ours`` against ``ref`` (same names)."""
    failures = []
    for name in TOLERANCED:
        kind, tol = design_tolerance(name, f_c)
        a, b = ours[name], ref[name]
        if kind == "rel":
            err = abs(a - b) / abs(b)
        elif kind == "abs":
            err = abs(a - b)
        else:
            err = abs(a - b) / mac
        if not err <= tol:
            failures.append(f"{name}: ours {a:.6g}, AVL {b:.6g}, error {err:.3g} > {tol}")
    assert not failures, "; ".join(failures)


@pytest.fixture(scope="session")
def avl_reference():
    """The AVL reference data of the paper's four named designs."""
    with open(DATA) as fh:
        return json.load(fh)


def reference_design_inputs(entry):
    i = entry["inputs"]
    return dict(taper=i["taper"], sweep_le=i["sweep_le_deg"], twist_tip=i["twist_tip_deg"],
                control_fraction=i["f_C"])
