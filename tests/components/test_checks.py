"""The package's derivative checks, as users run them on their own components."""

import numpy as np
import openmdao.api as om
import pytest

import uas_codesign_mdao.api as uas


class Parabola(om.ExplicitComponent):
    """y = x^2 (analytic partial), z = 3 x: its partial declared and left unfilled when
    ``forget`` (the silent zero a check must catch)."""

    def initialize(self):
        self.options.declare("forget", default=False)

    def setup(self):
        self.add_input("x", 1.5)
        self.add_output("y", 0.0)
        self.add_output("z", 0.0)
        self.declare_partials("*", "x")

    def compute(self, inputs, outputs):
        outputs["y"] = inputs["x"] ** 2
        outputs["z"] = 3.0 * inputs["x"]

    def compute_partials(self, inputs, partials):
        partials["y", "x"] = 2.0 * inputs["x"]
        if not self.options["forget"]:
            partials["z", "x"] = 3.0


def _problem(forget):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", Parabola(forget=forget), promotes=["*"])
    prob.model.add_design_var("x")
    prob.model.add_objective("y")
    prob.model.add_constraint("z", upper=10.0)
    prob.setup()
    return prob


def test_right_partials_pass_and_a_silent_zero_fails_naming_it():
    data = uas.check_partials(_problem(forget=False))
    assert data["c"]["y", "x"]["J_fwd"][0, 0] == pytest.approx(3.0)
    with pytest.raises(AssertionError, match=r"z.*x"):
        uas.check_partials(_problem(forget=True))


def test_totals_are_checked_entry_by_entry():
    data = uas.check_totals(_problem(forget=False))
    assert np.asarray(data["y", "x"]["J_fwd"])[0, 0] == pytest.approx(3.0)
    with pytest.raises(AssertionError,
                       match=r"total derivatives differ(.|\n)*\('z', 'x'\): largest difference 3"):
        uas.check_totals(_problem(forget=True))
