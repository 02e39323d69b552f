"""``uas-codesign trajectory``: solver flags, CSV/JSON trajectory files, figures.

One real solve (module fixture): the effectiveness optimum of a mission with a terrain
ridge, targets at several altitudes and two with radii, flown with non-default solver
flags; every file and figure test reads that run.
"""

import contextlib
import io
import json
import math
import re
import types

import numpy as np
import pytest
import yaml

from uas_codesign_mdao import cli, plots
from uas_codesign_mdao.cli import build_parser, main
from uas_codesign_mdao.flight import BSplineBasis, TrajectoryOptimizer, load_mission
from uas_codesign_mdao.trajectory_io import COLUMNS, HEADER, read_trajectory

MISSION = {
    "name": "ridge-and-radii",
    "inlet": [0.0, 0.0, 5.0],
    "outlet": [0.0, 100.0, 5.0],
    "targets": [{"position": [30.0, 40.0, 6.0], "radius": 3.0},
                {"position": [-30.0, 80.0, 9.0]},
                {"position": [-40.0, 20.0, 5.0], "radius": 2.0},
                {"position": [40.0, 60.0, 7.0]}],
    "terrain": {"clearance": 1.0, "ridges": [{"start": [-60.0, 50.0], "end": [60.0, 50.0],
                                              "height": 2.0, "width": 15.0}]},
}
#: non-default solver flags (a 14-function basis), measured to converge in ~35 iterations
FLAGS = ["--objective", "effectiveness", "--num-points", "81", "--num-breakpoints", "9",
         "--degree", "6", "--max-iter", "150", "--max-time", "30", "--time-budget", "45",
         "--num-samples", "151"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """One CLI run; the solver's result and the figures it drew are kept for the tests."""
    out = tmp_path_factory.mktemp("trajectory")
    mission_path = out / "mission.yaml"
    mission_path.write_text(yaml.safe_dump(MISSION))
    results, figures = [], {}
    real_solve = TrajectoryOptimizer.solve

    def solve(self, *args, **kwargs):
        results.append(real_solve(self, *args, **kwargs))
        return results[-1]

    def keep(name, plot):
        def wrapper(*args, **kwargs):
            figures[name] = plot(*args, **kwargs)
            return figures[name]
        return wrapper

    stdout, stderr = io.StringIO(), io.StringIO()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(TrajectoryOptimizer, "solve", solve)
        mp.setattr(plots, "trajectory_plot", keep("plan", plots.trajectory_plot))
        mp.setattr(plots, "trajectory_history_plot",
                   keep("history", plots.trajectory_history_plot))
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            rc = main(["trajectory", "--mission", str(mission_path), *FLAGS,
                       "--out", str(out)])
    return types.SimpleNamespace(rc=rc, out=out, result=results[-1], figures=figures,
                                 mission=load_mission(mission_path),
                                 stdout=stdout.getvalue(), stderr=stderr.getvalue())


def _no_work(*args, **kwargs):
    raise AssertionError("work started before the flags were checked")


@pytest.mark.parametrize("flags, message", [
    (["--num-points", "5"], "--num-points must be an integer in [11, 2001]; got 5"),
    (["--num-points", "5000"], "--num-points must be an integer in [11, 2001]; got 5000"),
    (["--degree", "3"], "--degree must be an integer in [4, 8]; got 3"),
    (["--degree", "9"], "--degree must be an integer in [4, 8]; got 9"),
    (["--num-breakpoints", "1"], "--num-breakpoints must be an integer in [2, 50]; got 1"),
    (["--max-iter", "-1"], "--max-iter must be an integer in [0, 100000]; got -1"),
    (["--max-time", "0"], "--max-time must be a number in [0.001, 3600]; got 0"),
    (["--max-time", "nan"], "--max-time must be a number in [0.001, 3600]; got nan"),
    (["--time-budget", "-1"], "--time-budget must be a number in [0.001, 36000]; got -1"),
    (["--num-samples", "1"], "--num-samples must be an integer in [2, 100001]; got 1"),
    (["--taper", "0"], "--taper must lie in [0.05, 1.0]; got 0"),
    (["--mission", "no_such_mission.yaml"], "cannot read mission file 'no_such_mission.yaml'"),
])
def test_bad_flags_are_one_line_before_any_work(tmp_path, capsys, monkeypatch, flags,
                                                message):
    import uas_codesign_mdao.flight as flight
    from uas_codesign_mdao.cli import flight_commands

    monkeypatch.setattr(flight_commands, "flat_coefficients", _no_work)
    monkeypatch.setattr(flight, "get_optimizer", _no_work)
    out = tmp_path / "out"
    assert main(["trajectory", *flags, "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("uas-codesign trajectory: error: ")
    assert message in err[0]
    assert not out.exists()


def _trajectory_help(capsys):
    with pytest.raises(SystemExit):
        main(["trajectory", "--help"])
    return " ".join(capsys.readouterr().out.split())


def test_help_gives_the_basis_size_rule_and_it_is_the_basis(capsys):
    help_text = _trajectory_help(capsys)
    assert "num_breakpoints - 1 + degree functions per flat output (default 13)" in help_text
    for degree in (4, 6, 8):
        for breakpoints in (2, 8, 50):
            assert BSplineBasis(degree, breakpoints).num_basis == breakpoints - 1 + degree


def test_default_settings_are_the_codesigns(monkeypatch, capsys):
    """Without flags the command flies exactly the co-design's trajectory settings."""
    import openmdao.api as om

    from uas_codesign_mdao import codesign

    built = {}

    class Built(Exception):
        pass

    def record(objective, mission, trajectory_options):
        built[objective] = trajectory_options
        if len(built) == 2:
            raise Built  # both seen: no need to set the co-design up
        return om.ExplicitComponent()

    monkeypatch.setattr(codesign, "TrajectoryComp", record)  # what the co-design builds
    with pytest.raises(Built):
        codesign.build_codesign_problem()
    args = build_parser().parse_args(["trajectory"])
    assert set(built) == {"efficiency", "effectiveness"}
    for objective, options in built.items():
        assert cli.trajectory_options_of_args(objective, args) == options
    assert built["efficiency"]["max_iter"] == 200  # the help's default is the co-design's
    assert "(default 200, the co-design's" in _trajectory_help(capsys)
    args = build_parser().parse_args(["trajectory", "--max-iter", "7", "--num-points", "51"])
    assert cli.trajectory_options_of_args("efficiency", args) == dict(
        built["efficiency"], max_iter=7, num_points=51)


def test_the_run_converged_with_the_flags_asked_for(run):
    assert run.rc == 0, run.stderr
    r = run.result
    assert r.success and r.objective == "effectiveness"
    # 9 breakpoints, degree 6: 14 basis functions per flat output
    assert r.coefficients.shape == (14, 4)
    meta = read_trajectory(run.out / "trajectory_effectiveness.json").metadata
    s = meta["settings"]
    assert (s["num_points"], s["num_breakpoints"], s["degree"], s["num_basis"]) == (81, 9, 6,
                                                                                    14)
    assert (s["max_iter"], s["max_time"], s["warmup"]) == (150, 30.0, None)
    assert s["time_budget"] == 45.0
    assert r.iterations <= 150
    assert "effectiveness: T_f" in run.stdout
    assert not (run.out / "trajectory_efficiency.csv").exists()  # one objective asked for


def test_csv_and_json_have_the_columns_and_units(run):
    names = ["time", "x", "y", "z", "psi", "phi", "theta", "vx", "vy", "vz", "wx", "wy",
             "wz", "speed", "alpha", "beta", "thrust", "omega", "delta1", "delta2", "r_z"]
    units = ["s", "m", "m", "m", "deg", "deg", "deg", "m/s", "m/s", "m/s", "deg/s", "deg/s",
             "deg/s", "m/s", "deg", "deg", "N", "rad/s", "deg", "deg", "N m"]
    header = (run.out / "trajectory_effectiveness.csv").read_text().splitlines()[0]
    assert header.split(",") == [f"{n} [{u}]" for n, u in zip(names, units)] == list(HEADER)
    payload = json.loads((run.out / "trajectory_effectiveness.json").read_text())
    assert [(c["name"], c["unit"]) for c in payload["columns"]] == list(zip(names, units))
    assert [c[:2] for c in COLUMNS] == list(zip(names, units))
    assert all(len(payload["data"][n]) == 151 for n in names)


def test_files_round_trip_to_the_results_sample(run):
    r = run.result
    csv_table = read_trajectory(run.out / "trajectory_effectiveness.csv")
    json_table = read_trajectory(run.out / "trajectory_effectiveness.json")
    # uniform in time, both ends included
    np.testing.assert_array_equal(csv_table.time, np.linspace(0.0, r.flight_time, 151))
    for table in (csv_table, json_table):
        ref = r.sample(table.time)
        back = table.as_sample()
        assert set(back) == set(ref)
        for key in ref:
            np.testing.assert_allclose(back[key], ref[key], rtol=1e-12, atol=1e-300,
                                       err_msg=key)
        # file units: angles in deg, the rest SI
        np.testing.assert_allclose(table["alpha"], np.degrees(ref["alpha"]), rtol=1e-15)
        np.testing.assert_allclose(table["wz"], np.degrees(ref["body_rates"][:, 2]),
                                   rtol=1e-15)
        np.testing.assert_array_equal(table["r_z"], ref["yaw_torque"])
    for name, _, _ in COLUMNS:  # the two files hold the same numbers, bit for bit
        np.testing.assert_array_equal(csv_table[name], json_table[name])


def test_json_metadata_describe_the_solve_and_the_trajectory(run):
    r, m = run.result, run.mission
    meta = read_trajectory(run.out / "trajectory_effectiveness.json").metadata
    assert (meta["objective"], meta["success"], meta["message"]) == (
        "effectiveness", True, r.message)
    assert meta["flight_time"] == meta["J_time"] == r.flight_time
    assert (meta["J_energy"], meta["objective_value"], meta["iterations"]) == (
        r.J_energy, r.objective_value, r.iterations)
    assert meta["solve_time"] == r.solve_time > 0
    assert list(meta["design_coefficients"].values()) == list(r.design_coefficients)
    assert meta["target_times"] == list(r.target_times)
    assert meta["mission_name"] == "ridge-and-radii"
    assert load_mission(meta["mission"]) == m  # the mission, every default filled in
    assert meta["maxima"]["bank"] == pytest.approx(math.degrees(r.maxima["bank"]), rel=1e-15)
    assert meta["design"]["taper"] == 0.47 and meta["coefficient_model"] == "paper"
    # the spline coefficients are the trajectory: the targets are touched (within their
    # radius, to the check's tolerance) at the recorded times
    s = meta["settings"]
    basis = BSplineBasis(s["degree"], s["num_breakpoints"], s["tau_end"])
    C = np.array(meta["spline_coefficients"]["values"])
    tau = np.array(meta["target_times"]) * s["tau_end"] / meta["flight_time"]
    np.testing.assert_allclose(tau, meta["spline_coefficients"]["tau_targets"], rtol=1e-14)
    hits = basis.matrix(tau) @ C[:, :3]
    assert meta["limit_violations"]["target_miss"] < 1e-6
    tol = meta["limit_violations"]["target_miss"] + 1e-9
    for hit, target in zip(hits, m.targets):
        assert np.linalg.norm(hit - target.position) <= target.radius + tol
    np.testing.assert_allclose(hits, r.sample(r.target_times)["position"], rtol=0,
                               atol=1e-12)


def test_csv_columns_obey_the_physics_and_the_limits(run):
    table = read_trajectory(run.out / "trajectory_effectiveness.csv")
    lim = run.mission.limits
    v = np.column_stack([table["vx"], table["vy"], table["vz"]])
    np.testing.assert_allclose(table["speed"], np.linalg.norm(v, axis=1), rtol=1e-12)
    # the speed column is the derivative of the position columns (central differences)
    dt = np.diff(table.time)[0]
    np.testing.assert_allclose(np.gradient(table["x"], dt)[1:-1], table["vx"][1:-1],
                               atol=0.05 * np.max(np.abs(table["vx"])))
    slack = 1e-3  # the solver's limit tolerance, a fraction of the range
    assert np.max(np.abs(table["phi"])) <= math.degrees(lim.bank_max) * (1 + slack)
    assert np.max(table["alpha"]) <= math.degrees(lim.alpha_max) * (1 + slack)
    assert np.max(table["thrust"]) <= lim.thrust_max * (1 + slack)
    ends = [table[n][[0, -1]] for n in ("x", "y", "z")]
    np.testing.assert_allclose(np.column_stack(ends), [run.mission.inlet, run.mission.outlet],
                               atol=1e-9)


def test_history_figure_shows_each_quantity_next_to_its_limit_lines(run):
    fig, r = run.figures["history"], run.result
    assert (run.out / "trajectory_effectiveness_history.png").read_bytes()[:8] == \
        b"\x89PNG\r\n\x1a\n"
    lim = run.mission.limits
    deg = math.degrees
    expected = {  # panel order: speed, alpha, beta, bank, thrust, r_z, delta1, delta2
        0: [], 1: [deg(lim.alpha_min), deg(lim.alpha_max)],
        2: [-deg(lim.beta_max), deg(lim.beta_max)], 3: [-deg(lim.bank_max), deg(lim.bank_max)],
        4: [lim.thrust_min, lim.thrust_max],
        5: [-lim.yaw_torque_max, lim.yaw_torque_max],
        6: [-deg(lim.deflection_max), deg(lim.deflection_max)],
        7: [-deg(lim.deflection_max), deg(lim.deflection_max)],
    }
    assert expected[1] == pytest.approx([-15.0, 15.0]) and expected[3] == pytest.approx(
        [-75.0, 75.0])
    smp = r.sample(np.linspace(0.0, r.flight_time, 400))
    curves = [smp["speed"], np.degrees(smp["alpha"]), np.degrees(smp["beta"]),
              np.degrees(smp["attitude"][:, 1]), smp["thrust"], smp["yaw_torque"],
              np.degrees(smp["delta1"]), np.degrees(smp["delta2"])]
    for i, ax in enumerate(fig.axes[:8]):
        limits = sorted(line.get_ydata()[0] for line in ax.get_lines()
                        if line.get_gid() == "limit")
        assert limits == pytest.approx(expected[i], rel=1e-12), ax.get_title()
        (curve,) = [line for line in ax.get_lines() if line.get_gid() == "history"]
        np.testing.assert_allclose(curve.get_ydata(), curves[i], rtol=1e-12, atol=1e-12)
        times = sorted(line.get_xdata()[0] for line in ax.get_lines()
                       if line.get_gid() == "target_time")
        np.testing.assert_allclose(times, r.target_times, rtol=1e-15)


def test_plan_figure_shows_radii_altitudes_terrain_and_the_band(run):
    fig, m, r = run.figures["plan"], run.mission, run.result
    assert (run.out / "trajectory_effectiveness.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    top, side = fig.axes[0], fig.axes[1]
    circles = sorted(((p.center, p.radius) for p in top.patches
                      if p.get_gid() == "target_radius"), key=lambda c: c[1])
    assert [c[1] for c in circles] == [2.0, 3.0]
    np.testing.assert_allclose([c[0] for c in circles], [[-40.0, 20.0], [30.0, 40.0]])
    texts = [t.get_text() for t in top.texts]
    for label in ("1: z 6 m, r 3 m", "2: z 9 m", "3: z 5 m, r 2 m", "4: z 7 m",
                  "ridge 2 m, width 15 m"):
        assert label in texts
    # terrain shading: filled contours up to the ridge's 2 m
    assert top.collections and max(fig.axes[2].get_ylim()) == pytest.approx(2.0, rel=0.05)
    band = {line.get_gid(): line.get_ydata()[0] for line in side.get_lines()
            if line.get_gid() in ("altitude_min", "altitude_max")}
    assert band == {"altitude_min": m.altitude_min, "altitude_max": m.altitude_max}
    (floor,) = [line for line in side.get_lines() if line.get_gid() == "terrain_floor"]
    p = r.sample(floor.get_xdata())["position"]
    np.testing.assert_allclose(floor.get_ydata(),
                               m.altitude_min + m.clearance + m.terrain(p[:, 0], p[:, 1]),
                               rtol=1e-12)
    (path,) = [line for line in side.get_lines() if line.get_gid() == "path"]
    # the flown path stays above that floor (to the solver's tolerance)
    assert np.min(path.get_ydata() - floor.get_ydata()) > -0.05


def test_a_failed_solve_still_writes_its_files_and_exits_1(tmp_path, capsys):
    assert main(["trajectory", "--objective", "effectiveness", "--max-iter", "3",
                 "--no-figures", "--num-samples", "11", "--out", str(tmp_path)]) == 1
    captured = capsys.readouterr()
    assert "effectiveness: FAILED (" in captured.out
    err = captured.err.strip().splitlines()
    assert len(err) == 1 and "effectiveness trajectory did not converge" in err[0]
    table = read_trajectory(tmp_path / "trajectory_effectiveness.json")
    assert table.metadata["success"] is False and table.metadata["message"] in err[0]
    assert len(table.time) == 11 and not list(tmp_path.glob("*.png"))


def test_reader_refuses_a_foreign_file_by_name(tmp_path):
    path = tmp_path / "other.csv"
    path.write_text("t [s],x [m]\n0.0,1.0\n")
    with pytest.raises(ValueError, match="not a trajectory file of this package"):
        read_trajectory(path)
    path = tmp_path / "other.json"
    path.write_text(json.dumps({"data": {}}))
    with pytest.raises(ValueError, match="not a uas-codesign-trajectory JSON file"):
        read_trajectory(path)


def test_your_own_coefficients_fly_as_the_design_they_came_from(tmp_path, capsys):
    # the file 'uas-codesign aero --json' writes, alpha_0 in deg: the same aircraft as the
    # aero chain's, so the same optimum
    assert main(["aero", "--json"]) == 0
    (tmp_path / "aero.json").write_text(capsys.readouterr().out)
    flags = ["--objective", "effectiveness", "--no-figures"]
    assert main(["trajectory", "--coefficients", str(tmp_path / "aero.json"), *flags,
                 "--out", str(tmp_path / "own")]) == 0
    assert main(["trajectory", *flags, "--out", str(tmp_path / "chain")]) == 0
    own = read_trajectory(tmp_path / "own" / "trajectory_effectiveness.json").metadata
    chain = read_trajectory(tmp_path / "chain" / "trajectory_effectiveness.json").metadata
    assert own["design_coefficients"] == chain["design_coefficients"]
    assert own["flight_time"] == chain["flight_time"] == pytest.approx(14.00, abs=0.01)
    assert own["coefficients_file"] == str(tmp_path / "aero.json") and "design" in chain
    # a flat file with the five of eq. 6 flies the paper's eq. 6a (no lift at zero angle)
    five = {n: v for n, v in json.loads((tmp_path / "aero.json").read_text())[
        "coefficients"].items() if n in ("kL", "kD", "k_l", "k_m", "k_n")}
    (tmp_path / "five.json").write_text(json.dumps(five))
    assert main(["trajectory", "--coefficients", str(tmp_path / "five.json"), *flags,
                 "--out", str(tmp_path / "five")]) == 0
    meta = read_trajectory(tmp_path / "five" / "trajectory_effectiveness.json").metadata
    assert [meta["design_coefficients"][n] for n in ("alpha_0", "kDi", "suction")] == [0.0] * 3
    assert meta["flight_time"] != own["flight_time"]


@pytest.mark.parametrize("content, message", [
    ('{"kL": 0.5, "k_l": 0.1, "k_m": 0.08, "k_n": 0.006}', r"coefficients are missing \['kD'\]"),
    ('{"kL": 0.5, "kD": 0.002, "k_l": 0.1, "k_m": 0.08, "k_n": 0.006, "kM": 1}',
     r"unknown coefficients \['kM'\]"),
    ('{"kL": 0.5, "kD": "low", "k_l": 0.1, "k_m": 0.08, "k_n": 0.006}',
     "every coefficient must be a number"),
    ('{"kL": 0.5, "kD": 0.002, "k_l": 0.1, "k_m": 0.08, "k_n": 0.006, "alpha_0": 30}',
     r"coefficient alpha_0 .* must lie in \[-20, 20\] deg; got 30 deg"),
    ("[0.5, 0.002]", "needs an object of coefficients by name"),
    ("{kL: 1}", "not JSON"),
])
def test_a_bad_coefficients_file_is_one_line(tmp_path, capsys, content, message):
    path = tmp_path / "k.json"
    path.write_text(content)
    assert main(["trajectory", "--coefficients", str(path), "--no-figures",
                 "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert re.search(rf"--coefficients '{re.escape(str(path))}': {message}", err), err
