"""NaN or inf from any component is a failed evaluation (recorded, the run goes on); a
design value outside its bounds is a clear error naming the field and its range."""

import numpy as np
import pytest

from uas_codesign_mdao.codesign import evaluate_design
from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver
from uas_codesign_mdao.drivers.problems import AnalyticComp, build_problem


@pytest.mark.parametrize("workers", [1, 2])
def test_nan_and_inf_outputs_are_failed_evaluations(tmp_path, monkeypatch, workers):
    compute = AnalyticComp.compute

    def corrupt(self, inputs, outputs):
        compute(self, inputs, outputs)
        x0 = inputs["x"][0]
        if x0 < 0.15:
            outputs["f"][0] = np.nan
        elif x0 > 0.85:
            outputs["f"][1] = np.inf

    monkeypatch.setattr(AnalyticComp, "compute", corrupt)
    driver = MultiObjectiveBayesianDriver(n_initial=10, max_infill=4, batch_size=2, seed=3,
                                          ref_point=(11.0, 11.0), n_validate=0,
                                          workers=workers, corr="matern52",
                                          ledger_file=str(tmp_path / "ledger.jsonl"))
    prob, _ = build_problem("zdt1", driver)
    prob.run_driver()
    x0 = np.array([driver.layout.to_physical(e["x"])[0] for e in driver.evaluations])
    bad = (x0 < 0.15) | (x0 > 0.85)
    assert bad.any() and not bad.all()
    ok = np.array([e["success"] for e in driver.evaluations])
    np.testing.assert_array_equal(ok, ~bad)
    for e in driver.evaluations:
        if not e["success"]:
            assert e["msg"] == "non-finite objective or constraint values"
            assert np.all(np.isnan(e["F"]))  # never an inf in the data or the front
    assert np.all(np.isfinite(driver.pareto["F"]["f1"]))
    assert np.all(np.isfinite(driver.pareto["F"]["f2"]))


@pytest.mark.parametrize("name, value, message", [
    ("taper", 1.5, r"taper must lie in \[0.05, 1.0\]; got 1.5"),
    ("sweep_le", -3.0, r"sweep_le must lie in \[0.0, 45.0\] deg; got -3.0"),
    ("control_fraction", np.nan, r"control_fraction must lie in \[0.0, 1.0\]; got nan"),
])
def test_design_values_outside_bounds_are_named(name, value, message):
    design = dict(taper=0.3, sweep_le=30.0, twist_tip=0.0, control_fraction=0.5)
    design[name] = value
    with pytest.raises(ValueError, match=message):
        evaluate_design(design)
