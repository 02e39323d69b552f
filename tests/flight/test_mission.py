"""Mission files: the default survey, and one clear message per bad field."""

import importlib.resources
import math

import pytest
import yaml

from uas_codesign_mdao.flight import Mission, MissionError, load_mission


def test_default_survey_mission():
    m = load_mission()
    assert isinstance(m, Mission)
    assert m.inlet == (0.0, 0.0, 5.0) and m.outlet == (0.0, 100.0, 5.0)
    assert [t.position for t in m.targets] == [(30.0, 40.0, 5.0), (-30.0, 80.0, 5.0),
                                               (-40.0, 20.0, 5.0), (40.0, 60.0, 5.0)]
    assert (m.altitude_min, m.altitude_max) == (1.0, 50.0)
    assert m.equal_end_speeds
    assert m.limits.alpha_max == pytest.approx(math.radians(15))
    assert m.limits.beta_max == pytest.approx(math.radians(5))
    assert m.limits.thrust_max == 25.0
    assert m.vehicle.mass == 2.5 and m.vehicle.kT == 2.5e-5


def _base():
    text = importlib.resources.files("uas_codesign_mdao").joinpath(
        "missions/survey.yaml").read_text()
    return yaml.safe_load(text)


@pytest.mark.parametrize("edit, message", [
    (lambda d: d.pop("inlet"), r"^inlet: missing \(required\)$"),
    (lambda d: d.update(inlet=[0, 0]), r"^inlet: expected a list of 3 numbers"),
    (lambda d: d["targets"][2].update(position=[1, "x", 5]),
     r"^targets\[2\]\.position\[1\]: expected a number, got 'x'$"),
    (lambda d: d["targets"][0].update(radius=-1), r"^targets\[0\]\.radius: must be >= 0"),
    (lambda d: d["targets"][1].update(position=[0, 0, 80]),
     r"^targets\[1\]\.position: altitude 80"),
    (lambda d: d["targets"][1].update(position=[30, 40, 5]),
     r"^targets\[1\]\.position: coincides with the previous waypoint$"),
    (lambda d: d["limits"].update(thrust_max=0), r"^limits\.thrust_max: must be positive"),
    (lambda d: d["limits"].update(bank_max=95), r"^limits\.bank_max: must be below 89 deg"),
    (lambda d: d["altitude"].update(max=0.5), r"^altitude\.max: must exceed altitude\.min"),
    (lambda d: d["vehicle"].update(mass=-2), r"^vehicle\.mass: must be positive"),
    (lambda d: d.update(wind=3), r"^wind: unknown key"),
    (lambda d: d["limits"].update(alpha=15), r"^limits\.alpha: unknown key"),
    (lambda d: d.update(equal_end_speeds="yes"), r"^equal_end_speeds: expected true or false"),
    (lambda d: d.update(terrain={"ridges": [{"start": [0, 0], "end": [1, 1], "height": 2}]}),
     r"^terrain\.ridges\[0\]\.width: missing \(required\)$"),
    # the bad-input campaign of issue 6
    (lambda d: d.pop("targets"), r"^targets: missing \(required\)$"),
    (lambda d: d.update(targets={"position": [0, 0, 5]}), r"^targets: expected a list"),
    (lambda d: d["targets"].append({"position": [30.0, 40.0, 5.0]}),
     r"^targets\[4\]\.position: duplicates targets\[0\]"),
    (lambda d: d["targets"][3].update(position=[40, 60, 0.5]),
     r"^targets\[3\]\.position: altitude 0.5 m outside the allowed band \[1, 50\]"),
    (lambda d: d.update(terrain={"clearance": 2.0, "ridges": [
        {"start": [-50.0, 40.0], "end": [50.0, 40.0], "height": 10.0, "width": 5.0}]}),
     r"^targets\[0\]\.position: altitude 5.0 m outside the allowed band \[13"),
    (lambda d: d["targets"][0].update(position=[30, 40]), r"^targets\[0\]\.position: expected "
                                                          r"a list of 3 numbers"),
    (lambda d: d["targets"].__setitem__(1, [1, 2, 3]), r"^targets\[1\]: expected a mapping"),
    (lambda d: d["vehicle"].update(mass=0), r"^vehicle\.mass: must be positive, got 0"),
    (lambda d: d["vehicle"].update(mass="2.5 kg"), r"^vehicle\.mass: expected a number"),
    (lambda d: d["vehicle"].update(kT=float("inf")), r"^vehicle\.kT: expected a finite"),
    (lambda d: d["limits"].update(beta_max=-5), r"^limits\.beta_max: must be positive"),
    (lambda d: d["limits"].update(deflection_max=0), r"^limits\.deflection_max: must be "
                                                     r"positive"),
    (lambda d: d["limits"].update(yaw_torque_max=True), r"^limits\.yaw_torque_max: expected "
                                                        r"a number, got True"),
    (lambda d: d["limits"].update(alpha_min=20), r"^limits\.alpha_min: must be below"),
    (lambda d: d["altitude"].update(min=float("nan")), r"^altitude\.min: expected a finite"),
    (lambda d: d.update(outlet=[0, 100, 60]), r"^outlet: altitude 60"),
    # the ground is at z = 0: a band below it is refused, not flown
    (lambda d: d["altitude"].update(min=-3.0), r"^altitude\.min: must be >= 0, got -3.0$"),
    (lambda d: d["vehicle"].update(inertia="plate"),
     r"^vehicle\.Ixx: give the inertias or vehicle\.inertia \('plate'\), not both$"),
    (lambda d: d["vehicle"].update(Iyy=-1e-3), r"^vehicle\.Iyy: must be positive"),
])
def test_bad_mission_fields_are_named(edit, message):
    data = _base()
    edit(data)
    with pytest.raises(MissionError, match=message):
        load_mission(data)


def test_unreadable_and_invalid_files(tmp_path):
    with pytest.raises(MissionError, match=r"cannot read mission file .*nope\.yaml"):
        load_mission(tmp_path / "nope.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("inlet: [0, 0, 5\noutlet: [")
    with pytest.raises(MissionError, match=r"is not valid YAML \(line \d+\)"):
        load_mission(bad)
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    with pytest.raises(MissionError, match=r"expected a mapping, got None"):
        load_mission(empty)
    with pytest.raises(MissionError, match=r"cannot read mission file .*: Is a directory"):
        load_mission(tmp_path)
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00garbage\x9c")
    with pytest.raises(MissionError, match=r"is not text"):
        load_mission(binary)


def test_terrain_ridge_elevation_and_clearance():
    data = _base()
    data["terrain"] = {"clearance": 2.0, "ridges": [
        {"start": [-50.0, 50.0], "end": [50.0, 50.0], "height": 10.0, "width": 5.0}]}
    m = load_mission(data)
    assert m.terrain(0.0, 50.0) == pytest.approx(10.0)
    assert m.terrain(0.0, 55.0) == pytest.approx(10.0 * math.exp(-1.0))
    assert m.terrain(80.0, 50.0) == pytest.approx(10.0 * math.exp(-(30 / 5) ** 2))
    data["targets"][0]["position"] = [0.0, 50.0, 5.0]  # inside the ridge
    with pytest.raises(MissionError, match=r"targets\[0\]\.position: altitude 5.0 m outside"):
        load_mission(data)
