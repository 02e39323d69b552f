"""CodesignSpec: one declaration from which the problem, the study's settings, the ledger
signature, the command line's flags and the docs' settings table are derived."""

import dataclasses
import pathlib

import pytest

from uas_codesign_mdao import cli
from uas_codesign_mdao import spec as specs
from uas_codesign_mdao.codesign import AERO_SETTINGS, build_codesign_problem, ledger_metadata
from uas_codesign_mdao.spec import (
    AeroSpec,
    CodesignSpec,
    DriverSpec,
    ExecutionSpec,
    SpecError,
    TrajectorySpec,
)

DOCS = pathlib.Path(__file__).parents[1] / "docs"


def _a_changed_spec():
    return CodesignSpec(aero=AeroSpec(coefficient_model="vlm", cd0=0.02, lattice=[6, 16]),
                        trajectory=TrajectorySpec(options={"num_points": 51}),
                        driver=DriverSpec(n_initial=8, max_infill=4, seed=7,
                                          options={"ref_point": [200.0, 30.0]}),
                        execution=ExecutionSpec(workers=1))


def test_json_round_trip_and_the_hash_of_what_is_computed():
    spec = _a_changed_spec()
    again = CodesignSpec.from_json(spec.to_json())
    assert again == spec and again.to_dict() == spec.to_dict()
    assert again.aero.lattice == (6, 16) and isinstance(again.aero.cd0, float)
    assert spec.sha256() == again.sha256()
    # the execution part never changes a result: not hashed, not stored
    assert spec.replace(execution=ExecutionSpec(workers=2)).sha256() == spec.sha256()
    assert "execution" not in spec.to_dict(execution=False)
    # every other setting is
    seen = {CodesignSpec().sha256(), spec.sha256()}
    for changed in (spec.replace(aero=spec.aero.replace(leading_edge_suction=0.5)),
                    spec.replace(trajectory=TrajectorySpec(options={"num_points": 53})),
                    spec.replace(driver=spec.driver.replace(seed=8)),
                    spec.replace(driver=spec.driver.replace(warm_start=False))):
        seen.add(changed.sha256())
    assert len(seen) == 6
    # frozen, the mappings read-only
    with pytest.raises(dataclasses.FrozenInstanceError):
        spec.driver.seed = 1
    with pytest.raises(TypeError):
        spec.trajectory.options["num_points"] = 11


@pytest.mark.parametrize("make, message", [
    (lambda: DriverSpec(max_infill=0), "max_infill (--infill) must be an integer >= 1; got 0"),
    (lambda: DriverSpec(seed=2**32), "seed (--seed) must be an integer in [0, 4294967295]"),
    (lambda: DriverSpec(n_initial=5), "n_initial (--initial) must be an integer >= 6 (a "
                                      "linear Kriging trend in 4 design variables has 5 terms)"),
    (lambda: DriverSpec(n_initial=1, options={"poly": "constant"}),
     "n_initial (--initial) must be an integer >= 2"),
    (lambda: DriverSpec(warm_start="yes"), "warm_start (--cold-starts) must be True or False"),
    (lambda: DriverSpec(options={"corr": "nope"}), "driver_options: "),
    (lambda: DriverSpec(options={"seed": 3}), "driver_options must not hold ['seed']"),
    (lambda: DriverSpec(options={"ledger_file": "x"}), "driver_options must not hold "
                                                       "['ledger_file']: they say where"),
    (lambda: AeroSpec(coefficient_model="avl"), "coefficient_model (--coefficient-model) "
                                                "must be one of"),
    (lambda: AeroSpec(cd0=0.01, drag_model="paper"), "cd0 (--cd0) applies to "
                                                     "drag_model='profile' only"),
    (lambda: AeroSpec(lattice=(0, 16)), "lattice must be an integer in [1, 400] (chordwise)"),
    (lambda: AeroSpec(lattice=(6,)), "lattice must be two integers"),
    (lambda: TrajectorySpec(options={"num_points": 5}), "num_points (--num-points) must be an "
                                                        "integer in [11, 2001]; got 5"),
    (lambda: TrajectorySpec(options={"margin": -1.0}), "margin must be a number"),
    (lambda: TrajectorySpec(options={"nope": 1}), "trajectory_options has unknown settings"),
    (lambda: ExecutionSpec(workers=0), "workers (--workers) must be an integer >= 1; got 0"),
    (lambda: CodesignSpec(aero={"cd0": 0.01}), "aero must be a AeroSpec"),
    (lambda: CodesignSpec.from_dict({"aero": {"cd_0": 0.01}}), "aero has no setting 'cd_0'"),
    (lambda: CodesignSpec.from_dict({"solver": {}}), "specification has no part 'solver'"),
    (lambda: CodesignSpec.from_json("{"), "specification is not JSON"),
])
def test_a_bad_setting_names_itself_its_flag_and_its_range(make, message):
    with pytest.raises(SpecError) as err:
        make()
    assert str(err.value).startswith(message), str(err.value)


def test_the_command_line_message_names_the_flag():
    err = SpecError("max_infill", "must be an integer >= 1; got 0", "--infill")
    assert err.for_command_line() == "--infill must be an integer >= 1; got 0"
    assert SpecError("lattice", "must be two integers").for_command_line() == (
        "lattice must be two integers")


def test_the_flags_are_the_declarations(capsys):
    """Every declared setting with a flag is a flag of 'run', with its default and help;
    the flags make the spec the settings say."""
    with pytest.raises(SystemExit):
        cli.main(["run", "--help"])
    text = "".join(capsys.readouterr().out.split())  # argparse wraps lines (and at hyphens)
    parser = cli.build_parser()
    defaults = parser.parse_args(["run"])
    for part in (AeroSpec, DriverSpec, ExecutionSpec):
        for f in specs.flag_fields(part):
            assert f.metadata["flag"] in text
            assert "".join(f.metadata["help"].split()) in text
            assert getattr(defaults, f.name) == f.default
    args = parser.parse_args(["run", "--initial", "8", "--infill", "4", "--cold-starts",
                              "--cd0", "0.02", "--num-points", "51", "--workers", "1"])
    assert cli.spec_of_args(args) == CodesignSpec(
        aero=AeroSpec(cd0=0.02), trajectory=TrajectorySpec(options={"num_points": 51}),
        driver=DriverSpec(n_initial=8, max_infill=4, warm_start=False),
        execution=ExecutionSpec(workers=1))
    assert cli.spec_of_args(parser.parse_args(["run"])) == CodesignSpec()


def test_the_builders_defaults_are_the_specs():
    assert dict(AERO_SETTINGS) == AeroSpec().as_dict()
    assert ledger_metadata(lattice=(6, 16), trajectory_options={"max_iter": 150}) == (
        CodesignSpec(aero=AeroSpec(lattice=(6, 16)),
                     trajectory=TrajectorySpec(options={"max_iter": 150}))
        .ledger_metadata(ledger_metadata()["mission_sha256"]))
    # the efficiency objective warms up from the effectiveness optimum; both fly the
    # co-design's iteration cap
    trajectory = TrajectorySpec(options={"num_points": 51})
    assert trajectory.settings("efficiency").warmup == "effectiveness"
    assert trajectory.settings("effectiveness").warmup is None
    assert trajectory.settings("efficiency").max_iter == 200
    assert trajectory.settings("efficiency").num_points == 51


def test_a_problem_built_from_a_spec_is_the_one_of_its_keywords(tmp_path):
    spec = _a_changed_spec()
    ledger = dict(ledger_file=str(tmp_path / "l.jsonl"))
    a = build_codesign_problem(spec, driver_options=ledger)
    b = build_codesign_problem(
        coefficient_model="vlm", cd0=0.02, lattice=(6, 16),
        trajectory_options={"num_points": 51},
        driver_options=dict(n_initial=8, max_infill=4, seed=7, ref_point=[200.0, 30.0],
                            workers=1, **ledger))
    keys = [k for k in a.driver.options if k not in ("callback", "failure_exceptions")]
    assert {k: a.driver.options[k] for k in keys} == {k: b.driver.options[k] for k in keys}
    assert a.driver.options["ledger_metadata"]["cd0"] == 0.02
    assert a.model.aero.options["num_chordwise"] == 6
    traj = a.model.trajectories
    assert traj.effectiveness.options["trajectory_options"] == {"num_points": 51,
                                                                "max_iter": 200,
                                                                "max_time": 60.0}
    # the default problem is the study's (uas-codesign run): the paper's budget and batch
    c = build_codesign_problem(driver_options=ledger)
    assert c.driver.options["n_initial"] == 39 and c.driver.options["batch_size"] == 2
    assert c.driver.options["corr"] == "matern52"
    with pytest.raises(TypeError, match="belong in it"):
        build_codesign_problem(spec, cd0=0.02)
    with pytest.raises(TypeError, match=r"driver_options \['seed'\] are settings of the "
                                        "problem"):
        build_codesign_problem(spec, driver_options=dict(seed=3))
    with pytest.raises(TypeError, match="spec must be a CodesignSpec"):
        build_codesign_problem("mission.yaml")


def test_the_docs_settings_table_is_the_declarations():
    text = (DOCS / "studies.md").read_text()
    begin, end = "<!-- settings table: spec.settings_table() -->", "<!-- end settings table -->"
    assert text.count(begin) == 1 and text.count(end) == 1
    table = text.split(begin)[1].split(end)[0].strip()
    assert table == specs.settings_table()
    # one row per declared setting
    n = sum(len(dataclasses.fields(p.default_factory)) for p in dataclasses.fields(CodesignSpec))
    assert len(table.splitlines()) == n + 2
