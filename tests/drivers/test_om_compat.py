"""The one module that touches OpenMDAO's private driver API."""

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao import _om_compat as compat
from uas_codesign_mdao.drivers.mobo_driver import MultiObjectiveBayesianDriver


class Flaky(om.ExplicitComponent):
    def setup(self):
        self.add_input("x", 1.0, units="m")
        self.add_output("y", 1.0, units="m**2")

    def compute(self, inputs, outputs):
        if inputs["x"] < 0:
            raise om.AnalysisError("negative x")
        if inputs["x"] > 10:
            raise ZeroDivisionError("boom")
        outputs["y"] = inputs["x"] ** 2


def _problem(tmp_path):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("c", Flaky(), promotes=["*"])
    # a second objective: the driver checks its layout (two or more) at final_setup
    prob.model.add_subsystem("d", om.ExecComp("z = -x", x={"units": "m"}, z={"units": "m"}),
                             promotes=["*"])
    prob.model.add_design_var("x", lower=-200.0, upper=2000.0, units="cm", ref=100.0)
    prob.model.add_objective("y", units="cm**2")
    prob.model.add_objective("z")
    prob.model.add_constraint("x", upper=5.0, lower=-1.0, alias="xc")
    driver = MultiObjectiveBayesianDriver()
    prob.driver = driver
    driver.add_recorder(om.SqliteRecorder(str(tmp_path / "c.sql")))
    prob.setup()
    prob.final_setup()
    return prob, driver


def test_metadata_in_the_variables_own_units(tmp_path):
    prob, driver = _problem(tmp_path)
    assert compat.problem_of(driver) is prob
    dvs, objs, cons = compat.responses_meta(driver)
    assert dvs["x"]["lower"] == pytest.approx(-200.0) and dvs["x"]["upper"] == 2000.0
    assert dvs["x"]["units"] == "cm" and dvs["x"]["size"] == 1
    assert list(objs) == ["y", "z"]
    assert cons["xc"]["upper"] == 5.0 and cons["xc"]["lower"] == -1.0


def test_recorded_cases_carry_success_and_message(tmp_path):
    prob, driver = _problem(tmp_path)

    def read():
        return compat.values_of(driver, "objective"), None

    results = []
    for x_cm in (150.0, -50.0):
        prob.set_val("x", x_cm, units="cm")
        results.append(compat.run_recorded_case(driver, "test_case", read))
    ok, msg, values = results[0]
    assert ok and msg == "" and values["y"] == pytest.approx([1.5 ** 2 * 1e4])
    assert not results[1][0]
    assert results[1][1].startswith("AnalysisError: ") and "negative x" in results[1][1]
    # not a failed design: recorded as a failed case (with its traceback), then raised
    prob.set_val("x", 5000.0, units="cm")
    with pytest.raises(ZeroDivisionError, match="boom"):
        compat.run_recorded_case(driver, "test_case", read)
    assert driver.iter_count == 3
    # a class named as a failure is one
    ok, msg, _ = compat.run_recorded_case(driver, "test_case", read,
                                          failures=(om.AnalysisError, ZeroDivisionError))
    assert not ok and msg.startswith("ZeroDivisionError: ") and msg.endswith("boom")
    prob.cleanup()
    cases = om.CaseReader(str(tmp_path / "c.sql")).get_cases("driver")
    assert [c.success for c in cases] == [1, 0, 0, 0]
    assert cases[1].msg == results[1][1]
    assert "Traceback" in cases[2].msg and 'raise ZeroDivisionError("boom")' in cases[2].msg
    np.testing.assert_allclose(cases[0].get_design_vars(scaled=False)["x"], [150.0])


def test_a_worker_reports_an_error_that_is_not_a_failed_design(tmp_path):
    prob, driver = _problem(tmp_path)

    def read():
        return compat.values_of(driver, "objective"), None

    prob.set_val("x", 5000.0, units="cm")
    ok, msg, result, outputs, inputs, error = compat.evaluate_model(driver, read)
    assert not ok and result is None and outputs.size and inputs.size
    exc, text = error
    assert isinstance(exc, ZeroDivisionError) and "in compute" in text and "boom" in text
    prob.set_val("x", -50.0, units="cm")
    ok, msg, _, _, _, error = compat.evaluate_model(driver, read)
    assert not ok and msg.startswith("AnalysisError: ") and error is None


class _Unpicklable(Exception):
    def __init__(self, a, b):  # pickling passes only args: cannot be rebuilt
        super().__init__(f"{a}/{b}")


def test_an_exception_that_does_not_pickle_becomes_a_runtime_error_naming_it():
    exc = compat.picklable(_Unpicklable(1, 2))
    assert type(exc) is RuntimeError and "_Unpicklable: 1/2" in str(exc)
    same = KeyError("k")
    assert compat.picklable(same) is same


class Picky(om.ExplicitComponent):
    """y = x^2 for |x| <= 1; raises past it (like a design past its bound), also for a
    complex step off x = 1."""

    def setup(self):
        self.add_input("x", 1.0)
        self.add_output("y", 1.0)
        self.declare_partials("y", "x", method="cs")

    def compute(self, inputs, outputs):
        if abs(inputs["x"][0]) > 1.0:
            raise om.AnalysisError(f"x = {inputs['x'][0]} is past 1")
        outputs["y"] = inputs["x"] ** 2


def _picky_problem(approx):
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("ivc", om.IndepVarComp("x", 1.0), promotes=["*"])
    prob.model.add_subsystem("c", Picky(), promotes=["*"])
    prob.model.add_subsystem("twice", om.ExecComp("z = 2 * y"), promotes=["*"])
    prob.model.add_design_var("x")
    prob.model.add_objective("z")
    if approx:
        prob.model.approx_totals(**approx)
    prob.setup(force_alloc_complex=True)
    prob.run_model()
    return prob


#: z = 2 x^2 at x = 0.5: forward difference of step 0.1 and the exact derivative
@pytest.mark.parametrize("method, dz_dx", [("fd", 2 * (2 * 0.5 + 0.1)), ("cs", 2.0)])
def test_a_failed_total_step_leaves_the_model_as_it_was(method, dz_dx):
    """OpenMDAO 3.45 leaves the stepped value in the model; restored, the next run and
    the next (valid) derivative start from the design that was set."""
    prob = _picky_problem(dict(method=method, step=0.1))
    with compat.restoring_failed_steps(), pytest.raises(om.AnalysisError, match="past 1"):
        prob.compute_totals()
    assert prob.get_val("x")[0] == 1.0
    assert prob.get_val("y")[0] == 1.0 and prob.get_val("z")[0] == 2.0
    prob.run_model()
    assert prob.get_val("z")[0] == 2.0
    prob.set_val("x", 0.5)
    prob.run_model()
    assert prob.compute_totals()["z", "x"][0, 0] == pytest.approx(dz_dx, rel=1e-9)
    assert prob.get_val("x")[0] == 0.5 and prob.get_val("z")[0] == 0.5


def test_a_failed_partial_step_leaves_the_component_as_it_was():
    prob = _picky_problem(None)
    with compat.restoring_failed_steps(), pytest.raises(om.AnalysisError, match="past 1"):
        prob.check_partials(method="fd", step=0.1, out_stream=None)
    # the component's own input (not its source) and output
    assert prob.get_val("c.x", from_src=False)[0] == 1.0 and prob.get_val("c.y")[0] == 1.0


def test_restoring_is_opt_in_installed_once_and_changes_nothing_on_success():
    from openmdao.approximation_schemes.finite_difference import FiniteDifference

    # (that importing the package changes nothing in OpenMDAO is
    # tests/test_package.py::test_importing_the_package_changes_nothing_outside_it)
    # without it OpenMDAO 3.45 leaves the stepped value in the model (the reproducer
    # of docs/openmdao_behaviours.md)
    original = FiniteDifference.compute_approx_col_iter
    assert not compat.restoring()
    prob = _picky_problem(dict(method="fd", step=0.1))
    with pytest.raises(om.AnalysisError, match="past 1"):
        prob.compute_totals()
    assert prob.get_val("x")[0] == pytest.approx(1.1)
    # a block installs it and takes it out again; blocks nest
    with compat.restoring_failed_steps():
        with compat.restoring_failed_steps():
            assert FiniteDifference.compute_approx_col_iter.restores_after_failure
        assert compat.restoring()
        prob = _picky_problem(dict(method="fd", step=-1e-3))
        assert prob.compute_totals()["z", "x"][0, 0] == pytest.approx(2 * (2 - 1e-3),
                                                                       rel=1e-9)
    assert FiniteDifference.compute_approx_col_iter is original and not compat.restoring()
    # for good: idempotent, and a block does not take it out
    try:
        compat.restore_after_failed_steps()
        method = FiniteDifference.compute_approx_col_iter
        compat.restore_after_failed_steps()
        assert FiniteDifference.compute_approx_col_iter is method
        assert method.restores_after_failure
        with compat.restoring_failed_steps():
            pass
        assert FiniteDifference.compute_approx_col_iter is method
    finally:
        compat.stop_restoring_failed_steps()
    assert FiniteDifference.compute_approx_col_iter is original and not compat.restoring()
