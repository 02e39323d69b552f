"""The mission suite (missions/suite/*.yaml and the packaged survey) and its loader."""

import dataclasses
import pathlib

import numpy as np
import pytest

from uas_codesign_mdao.flight import load_mission
from uas_codesign_mdao.flight.mission import SUITE_SURVEY, suite_missions

SUITE = suite_missions()


def test_suite_lists_every_file_sorted_with_the_packaged_survey():
    suite_dir = pathlib.Path(SUITE["slalom"]).parent
    files = sorted(p.stem for p in suite_dir.glob("*.yaml"))
    assert list(SUITE) == sorted(files + [SUITE_SURVEY])
    assert len(SUITE) >= 9
    # the survey entry is the packaged default mission itself, not a copy
    assert load_mission(SUITE[SUITE_SURVEY]) == load_mission(None)
    assert pathlib.Path(SUITE[SUITE_SURVEY]).parent == suite_dir.parent


def test_loader_is_deterministic():
    assert suite_missions() == SUITE
    assert list(suite_missions().items()) == list(SUITE.items())


@pytest.mark.parametrize("name", sorted(SUITE))
def test_suite_mission_loads_with_its_name_and_a_header(name):
    mission = load_mission(SUITE[name])
    assert mission.name == name
    text = pathlib.Path(SUITE[name]).read_text()
    assert text.startswith("#")
    if name != SUITE_SURVEY:
        # the header states the hand-checked flyability numbers
        assert "tightest sustained turn" in text and "This mission:" in text


def _signature(mission):
    return (tuple(np.round(mission.waypoints, 6).ravel()),
            tuple(t.radius for t in mission.targets), mission.ridges,
            mission.altitude_min, mission.altitude_max)


def test_suite_missions_are_distinct_and_cover_the_issue():
    missions = {name: load_mission(path) for name, path in SUITE.items()}
    assert len({_signature(m) for m in missions.values()}) == len(missions)
    counts = sorted(len(m.targets) for m in missions.values())
    assert counts[0] == 1 and counts[-1] == 6
    assert sum(bool(m.ridges) for m in missions.values()) >= 2
    widths = {r.width for m in missions.values() for r in m.ridges}
    assert len(widths) >= 2
    assert any(t.radius > 0 for m in missions.values() for t in m.targets)
    # every mission flies the default limits and vehicle: its header numbers apply
    for m in missions.values():
        assert dataclasses.asdict(m.limits) == dataclasses.asdict(load_mission(None).limits)
        assert m.vehicle == load_mission(None).vehicle
    ring = missions["ring"]
    assert np.linalg.norm(np.subtract(ring.outlet, ring.inlet)) < 20.0
    climb = missions["climb_to_high_outlet"]
    assert climb.outlet[2] - climb.inlet[2] >= 30.0
