"""The assembled co-design and sequential problems, the study folder, the CLI, XDSM."""

import json
import pathlib

import numpy as np
import openmdao.api as om
import pytest

from tests.conftest import available
from uas_codesign_mdao.cli import main
from uas_codesign_mdao.codesign import (
    DESIGN_UNITS,
    PAPER_DRIVER_OPTIONS,
    build_codesign_problem,
    build_sequential_problem,
    design_of,
    evaluate_design,
)
from uas_codesign_mdao.drivers.ledger import read_ledger
from uas_codesign_mdao.study import choose_designs
from uas_codesign_mdao.xdsm import codesign_xdsm, model_graph, write_diagrams

#: default design, the co-design's default settings: a regression value
#: (tests/regression/values.json holds its command, commit and versions)
DEFAULT_ENERGY = json.loads((pathlib.Path(__file__).parents[1] / "regression" / "values.json")
                            .read_text())["values"]["codesign.default.J_energy"]


def test_small_codesign_run_records_every_case(tmp_path):
    prob = build_codesign_problem(
        driver_options=dict(n_initial=6, max_infill=1, n_validate=1, seed=3,
                            ledger_file=str(tmp_path / "ledger.jsonl")),
        recorder=str(tmp_path / "cases.sql"))
    # the default design is loaded, and the model runs it
    prob.run_model()
    assert prob.get_val("J_energy")[0] == pytest.approx(DEFAULT_ENERGY, rel=1e-3)
    assert prob.get_val("Cm_alpha")[0] < 0 < prob.get_val("Cn_beta")[0]
    prob.run_driver()
    prob.cleanup()
    driver = prob.driver
    cases = om.CaseReader(str(tmp_path / "cases.sql")).get_cases("driver")
    assert len(cases) == len(driver.evaluations) == 8
    for case, entry in zip(cases, driver.evaluations):
        assert bool(case.success) == entry["success"]
        if entry["success"]:
            np.testing.assert_allclose([case["J_energy"][0], case["J_time"][0]], entry["F"],
                                       rtol=1e-12)
            # constraints as g <= 0: Cm_alpha + margin, margin - Cn_beta
            np.testing.assert_allclose(entry["G"], [case["Cm_alpha"][0] + 1e-3,
                                                    1e-3 - case["Cn_beta"][0]], atol=1e-12)
            assert case["trajectories.efficiency.success"][0] == 1.0
    assert driver.pareto["index"].size >= 1
    for i in driver.pareto["index"]:
        assert np.all(driver.evaluations[i]["G"] <= 0)
    # the paper's surrogate kernel and acquisition seeding, not the driver's defaults
    assert driver.options["corr"] == "matern52" and driver.options["front_candidates"] == 0
    assert set(driver.surrogates.kernels_in_use()) == {"matern52"}


def test_driver_options_override_the_paper_settings(tmp_path):
    prob = build_codesign_problem(driver_options=dict(
        corr="auto", front_candidates=100, ledger_file=str(tmp_path / "l.jsonl")))
    assert prob.driver.options["corr"] == "auto"
    assert prob.driver.options["front_candidates"] == 100
    assert PAPER_DRIVER_OPTIONS == {"corr": "matern52", "front_candidates": 0}


def test_sequential_baseline_returns_a_stable_design():
    prob = build_sequential_problem()
    prob.run_model()
    ld_default = prob.get_val("LD_cruise")[0]
    assert prob.run_driver().success
    design = design_of(prob)
    assert prob.get_val("Cm_alpha")[0] <= -1e-3 + 1e-6
    assert prob.get_val("Cn_beta")[0] >= 1e-3 - 1e-6
    assert prob.get_val("LD_cruise")[0] > ld_default
    # one aircraft: the static L/D it maximized is the flat model's that the trajectories
    # fly, with the same CD0 (the build-up's) in the lattice's CL / (CD0 + CDi)
    res = evaluate_design(design)
    assert res["success"], res["message"]
    assert res["J_energy"] > 0 and res["J_time"] > 0
    assert res["LD_cruise"] == pytest.approx(prob.get_val("LD_cruise")[0], rel=1e-10)
    assert res["CD0"] == pytest.approx(prob.get_val("CD0")[0], rel=1e-12)
    assert prob.get_val("LD_lattice")[0] == pytest.approx(
        prob.get_val("CL")[0] / (prob.get_val("CD0")[0] + prob.get_val("CDi")[0]), rel=1e-12)
    # the paper's drag model: the lattice's L/D still gets a CD0 (the build-up's)
    paper = build_sequential_problem(drag_model="paper", zero_lift_angle="none",
                                     leading_edge_suction=0.0)
    paper.run_model()
    assert paper.get_val("LD_cruise")[0] < 3 < 10 < paper.get_val("LD_lattice")[0]


def test_the_sequential_baseline_is_one_problem_equal_to_its_two_steps():
    """build_sequential: the airframe's SLSQP inside a SubmodelComp feeding the co-design's
    trajectory components; one run_model gives the two-step baseline's design and
    objectives (build_sequential_problem, then evaluate_design)."""
    from uas_codesign_mdao.codesign import build_sequential

    one = build_sequential()
    one.run_model()
    assert one.model.airframe.problem.driver.result.success
    two = build_sequential_problem()
    assert two.run_driver().success
    design = design_of(two)
    assert design_of(one) == pytest.approx(design, rel=1e-12)
    res = evaluate_design(design)
    assert one.get_val("J_energy")[0] == pytest.approx(res["J_energy"], rel=1e-9)
    assert one.get_val("J_time")[0] == pytest.approx(res["J_time"], rel=1e-9)
    assert one.get_val("LD_cruise")[0] == pytest.approx(two.get_val("LD_cruise")[0], rel=1e-12)


def test_the_sequential_command_writes_its_design_and_trajectories(tmp_path, capsys):
    """uas-codesign sequential --mission FILE --out DIR: the step-1 design and both
    steps' numbers in sequential.json (units stated), the trajectories beside it, equal to
    the library's (build_sequential_problem, evaluate_design)."""
    import uas_codesign_mdao
    from uas_codesign_mdao.trajectory_io import read_trajectory

    survey = pathlib.Path(uas_codesign_mdao.__file__).parent / "missions" / "survey.yaml"
    out = tmp_path / "baseline"
    assert main(["sequential", "--mission", str(survey), "--out", str(out)]) == 0
    record = json.loads((out / "sequential.json").read_text())
    assert record["step1_airframe"]["converged"] and record["mission"]
    assert record["units"]["J_energy"] == "N*s" and record["units"]["sweep_le"] == "deg"
    prob = build_sequential_problem(mission=str(survey))
    prob.run_driver()
    assert record["design"] == pytest.approx(design_of(prob), rel=1e-12)
    step2 = record["step2_trajectories"]
    assert step2["success"] and step2["Cm_alpha"] <= -1e-3 + 1e-6
    for objective, name in (("efficiency", "J_energy"), ("effectiveness", "J_time")):
        table = read_trajectory(out / f"trajectory_{objective}.json")
        assert table.metadata["architecture"] == "sequential"
        assert table.time[-1] == pytest.approx(table.metadata["flight_time"], rel=1e-12)
        assert table.metadata[name] == pytest.approx(step2[name], rel=1e-12)
        assert (out / f"trajectory_{objective}.csv").exists()
    assert f"wrote {out / 'sequential.json'}" in capsys.readouterr().out


def test_choose_designs_extremes_and_knee():
    F = np.array([[1.0, 10.0], [2.0, 3.0], [3.0, 2.5], [10.0, 1.0]])
    assert choose_designs(F) == {"best J_energy": 0, "best J_time": 3, "knee": 1}


def test_xdsm_shows_every_component_and_connection(tmp_path):
    prob = build_codesign_problem(driver_options=dict(ledger_file=str(tmp_path / "l.jsonl")))
    x = codesign_xdsm(prob)
    components, edges = model_graph(prob)
    labels = {s.label for s in x.systems}
    expected = {"aero.geometry", "aero.vlm", "aero.profile_drag", "aero.coefficients",
                "aero.performance", "trajectories.efficiency", "trajectories.effectiveness"}
    assert {p for p, _ in components} == expected
    for path in expected:
        assert r"\text{" + path.replace("_", r"\_") + "}" in labels
    drawn = {(c.src, c.target): c.label for c in x.connections}
    for (src, tgt), names in edges.items():
        key = (src.replace(".", "_") if src != "driver" else "driver",
               tgt.replace(".", "_") if tgt != "driver" else "driver")
        assert key in drawn, key
        for name in names:
            assert r"\text{" + name.replace("_", r"\_") + "}" in drawn[key]
    # the data the paper's architecture shows
    assert "kL" in edges["aero.coefficients", "trajectories.efficiency"]
    assert edges["driver", "aero.geometry"] == ["control_fraction", "sweep_le", "taper",
                                               "twist_tip"]
    assert "J_energy" in edges["trajectories.efficiency", "driver"]
    assert "Cn_beta" in edges["aero.vlm", "driver"]
    # the drag build-up feeds kD; the zero-lift angle reaches the trajectories
    assert edges["aero.profile_drag", "aero.coefficients"] == ["CD0"]
    assert "alpha_0" in edges["aero.coefficients", "trajectories.effectiveness"]
    # the efficiency solve starts from the effectiveness optimum: a connection
    assert edges["trajectories.effectiveness", "trajectories.efficiency"] == ["optimum"]
    written = write_diagrams(tmp_path / "xdsm", pdf=True)
    assert (tmp_path / "xdsm" / "codesign.tex").exists()
    assert (tmp_path / "xdsm" / "sequential.tex").exists()
    if available("pdflatex"):  # skipped part, failed under UAS_CODESIGN_REQUIRE_ALL=1
        assert (tmp_path / "xdsm" / "codesign.pdf").stat().st_size > 1000
        assert tmp_path / "xdsm" / "sequential.pdf" in written


def test_cli_run_report_and_resume(tmp_path, capsys):
    out = tmp_path / "study"
    # --time-budget at its default: the study records it, the results do not change
    args = ["run", "--initial", "6", "--infill", "1", "--validate", "1", "--seed", "1",
            "--quiet", "--time-budget", "60", "--out", str(out)]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert json.loads((out / "settings.json").read_text())["spec"]["trajectory"] == {
        "options": {"time_budget": 60.0}}
    assert "| default |" in text and "hypervolume" in text
    assert "pareto.png" in text.strip().splitlines()[-1]  # the run made its figures
    summary = json.loads((out / "summary.json").read_text())
    cases = om.CaseReader(str(out / "cases.sql")).get_cases("driver")
    assert summary["n_evaluations"] == len(cases) == 8
    assert summary["n_failed"] == sum(not c.success for c in cases)
    assert summary["default"]["J_energy"] == pytest.approx(DEFAULT_ENERGY, rel=1e-3)
    assert summary["seed"] == 1 and len(summary["ref_point"]) == 2
    for p in summary["pareto"]:
        # two workers record the cases as they finish: find the Pareto design's by its
        # design variables (in the interface units)
        case = next(c for c in cases if all(
            c.get_val(name, units=DESIGN_UNITS[name])[0] == pytest.approx(p[name], rel=1e-12)
            for name in DESIGN_UNITS))
        assert case["J_energy"][0] == pytest.approx(p["J_energy"], rel=1e-12)
    assert set(summary["chosen"]) == {"best J_energy", "best J_time", "knee"}
    table = (out / "table1.md").read_text().splitlines()
    assert len(table) == 2 + 4 and table[2].startswith("| default | 0.470 | 37.50")
    for png in ("pareto", "hypervolume", "planforms", "trajectories_efficiency",
                "trajectories_effectiveness"):
        assert (out / f"{png}.png").stat().st_size > 10_000, png
    # report rebuilds the same summary from the records
    (out / "summary.json").unlink()
    capsys.readouterr()
    assert main(["report", str(out), "--no-figures"]) == 0
    # report names what it wrote, and only that
    assert capsys.readouterr().out.strip().splitlines()[-1] == \
        f"written to {out}: summary.json, table1.md"
    rebuilt = json.loads((out / "summary.json").read_text())
    assert rebuilt["pareto"] == summary["pareto"]
    # a crash in the DoE after evaluation 5: the ledger up to there (evaluation 5 in
    # flight: started, not done), no checkpoint yet (one is written per infill), no results
    lines = (out / "ledger.jsonl").read_text().splitlines()
    keep = [line for line in lines
            if json.loads(line).get("index", -1) <= 4 or json.loads(line)["event"] == "header"
            or (json.loads(line)["index"] == 5 and json.loads(line)["event"] == "start")]
    (out / "ledger.jsonl").write_text("\n".join(keep) + "\n")
    (out / "ledger.checkpoint.json").unlink()
    (out / "driver.json").unlink()
    assert main(["resume", str(out), "--quiet", "--no-figures"]) == 0
    resumed = json.loads((out / "summary.json").read_text())
    assert resumed["n_evaluations"] == 8
    assert resumed["pareto"] == summary["pareto"]
    assert (out / "cases_resume1.sql").exists()
    assert len(om.CaseReader(str(out / "cases_resume1.sql")).get_cases("driver")) == 3
    # resuming the finished study says so and changes nothing (but the lock file, which
    # names the process that holds the folder while it reads it)
    def files():
        return {p.name: (p.stat().st_mtime_ns, p.stat().st_size) for p in out.iterdir()
                if p.name != "study.lock"}

    before = files()
    capsys.readouterr()
    assert main(["resume", str(out), "--quiet", "--no-figures"]) == 0
    said = capsys.readouterr().out
    assert "is complete (8 evaluations" in said and "nothing changed" in said
    assert files() == before
    # a second run into the same folder is refused with one line
    assert main(args) == 2
    assert "already holds a study" in capsys.readouterr().err


def test_cli_run_whose_every_doe_design_fails_ends_in_one_line(tmp_path, capsys):
    """One IPOPT iteration per solve: no trajectory converges, so no DoE design succeeds;
    the run stops after the DoE with the first failure and the ledger's path."""
    out = tmp_path / "study"
    assert main(["run", "--initial", "6", "--infill", "1", "--validate", "1", "--quiet",
                 "--no-figures", "--max-iter", "1", "--workers", "2", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith("uas-codesign run: error: every one of the 6 DoE designs "
                             "failed; the first (evaluation 0): ")
    assert err[0].endswith(f"every evaluation is in {out / 'ledger.jsonl'}")
    assert "ref_point" not in err[0]
    done = read_ledger(out / "ledger.jsonl").done
    assert len(done) == 6 and not any(r["success"] for r in done.values())


def test_every_builder_has_the_aircraft_models_defaults():
    """AERO_SETTINGS is the one list of the aircraft model's defaults: every builder,
    the study and the CLI take the same ones."""
    import inspect

    from uas_codesign_mdao import cli, codesign, study

    builders = [codesign.build_codesign_problem, codesign.build_sequential_problem,
                codesign.evaluate_design, codesign.ledger_metadata, study.run]
    for builder in builders:
        params = inspect.signature(builder).parameters
        for name, default in codesign.AERO_SETTINGS.items():
            if name in params:
                assert params[name].default == default, (builder.__name__, name)
    for command in ("aero", "designs", "run", "trajectory", "sequential"):
        args = cli.build_parser().parse_args([command])
        for name, default in codesign.AERO_SETTINGS.items():
            if name != "lattice":
                assert getattr(args, name) == default, (command, name)


def test_recorded_names_follow_the_model_so_openmdao_has_nothing_to_warn(tmp_path):
    """RECORDED names CD0, which the paper's drag model does not compute: the builder
    drops it for that model (OpenMDAO warns about an include matching nothing)."""
    import warnings

    paper = dict(drag_model="paper", zero_lift_angle="none", leading_edge_suction=0.0)
    for settings, has_cd0 in ((paper, False), ({}, True)):
        prob = build_codesign_problem(recorder=str(tmp_path / "cases.sql"), **settings)
        includes = prob.driver.recording_options["includes"]
        assert ("CD0" in includes) == has_cd0 and "trajectories.*" in includes
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            prob.final_setup()
        assert not [w for w in caught if "No matches for pattern" in str(w.message)]
        prob.cleanup()
