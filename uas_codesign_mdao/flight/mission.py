"""Missions: survey targets, altitude band, flight limits, terrain and the vehicle.

Pure Python/numpy. A mission is read from YAML (``missions/survey.yaml`` is the
paper's, the default) or from a dict with the same layout, and validated: a bad
mission gives one :class:`MissionError` whose message names the field
(``targets[2].position``) and what was expected.
"""

import importlib.resources
import math
import pathlib
from dataclasses import dataclass, field

import numpy as np
import yaml

from .dynamics import INERTIA_MODELS, Vehicle

#: the altitude band's width beyond which margins stop growing [m] (see altitude_span)
ALTITUDE_SPAN_MAX = 50.0


def altitude_span(mission):
    """The altitude band's width, at most 50 m [m].

    The unit of the trajectory's altitude and terrain margins and of their relative
    violations. Capped so that a tall band does not move the floor by metres (a
    1-200 m band with margin 0.01 would raise it by 2 m, over a low target); the
    paper's 1-50 m band is unaffected.
    """
    return min(mission.altitude_max - mission.altitude_min, ALTITUDE_SPAN_MAX)


class MissionError(ValueError):
    """A mission file or dict is invalid; the message names the field."""


@dataclass(frozen=True)
class Target:
    """A survey target: a point the trajectory touches (or passes within radius of)."""

    position: tuple
    radius: float = 0.0


@dataclass(frozen=True)
class Ridge:
    """A terrain ridge: Gaussian cross-section ``height exp(-(d/width)^2)`` around a segment."""

    start: tuple
    end: tuple
    height: float
    width: float

    def elevation(self, x, y, lib=np):
        """Terrain height at (x, y) (numpy arrays or CasADi expressions)."""
        ax, ay = self.start
        bx, by = self.end
        dx, dy = bx - ax, by - ay
        length2 = dx * dx + dy * dy
        if length2 > 0:
            t = ((x - ax) * dx + (y - ay) * dy) / length2
            t = lib.fmin(lib.fmax(t, 0.0), 1.0)
        else:
            t = 0.0
        ex, ey = x - (ax + t * dx), y - (ay + t * dy)
        return self.height * lib.exp(-(ex * ex + ey * ey) / self.width ** 2)


@dataclass(frozen=True)
class Limits:
    """Flight limits in SI units (angles in rad)."""

    alpha_max: float = math.radians(15.0)
    alpha_min: float = math.radians(-15.0)
    beta_max: float = math.radians(5.0)
    thrust_min: float = 0.0
    thrust_max: float = 25.0
    bank_max: float = math.radians(75.0)
    deflection_max: float = math.radians(25.0)
    yaw_torque_max: float = 0.1


@dataclass(frozen=True)
class Mission:
    """A validated mission.

    Attributes
    ----------
    name : str
    inlet, outlet : tuple of 3 floats
        Start and end positions [m].
    targets : tuple of Target
        Touched in this order.
    altitude_min, altitude_max : float
        Altitude band [m] (ground clearance and ceiling).
    equal_end_speeds : bool
        Impose equal speeds at the ends, ``|v(0)| = |v(T_f)|``.
    limits : Limits
    ridges : tuple of Ridge
    clearance : float
        Minimum height above the terrain ridges [m].
    vehicle : Vehicle
    """

    name: str = "survey"
    inlet: tuple = (0.0, 0.0, 5.0)
    outlet: tuple = (0.0, 100.0, 5.0)
    targets: tuple = ()
    altitude_min: float = 1.0
    altitude_max: float = 50.0
    equal_end_speeds: bool = True
    limits: Limits = field(default_factory=Limits)
    ridges: tuple = ()
    clearance: float = 0.0
    vehicle: Vehicle = field(default_factory=Vehicle)

    @property
    def waypoints(self):
        """Inlet, target positions and outlet, (n + 2, 3)."""
        return np.array([self.inlet] + [t.position for t in self.targets] + [self.outlet])

    def terrain(self, x, y, lib=np):
        """Terrain elevation above the ground plane at (x, y)."""
        total = 0.0
        for ridge in self.ridges:
            total = total + ridge.elevation(x, y, lib)
        return total


def _number(value, path, positive=False, nonnegative=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise MissionError(f"{path}: expected a number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise MissionError(f"{path}: expected a finite number, got {value!r}")
    if positive and value <= 0:
        raise MissionError(f"{path}: must be positive, got {value!r}")
    if nonnegative and value < 0:
        raise MissionError(f"{path}: must be >= 0, got {value!r}")
    return value


def _vector(value, path, size):
    if not isinstance(value, (list, tuple)) or len(value) != size:
        raise MissionError(f"{path}: expected a list of {size} numbers, got {value!r}")
    return tuple(_number(v, f"{path}[{i}]") for i, v in enumerate(value))


def _mapping(value, path):
    if not isinstance(value, dict):
        raise MissionError(f"{path}: expected a mapping, got {value!r}")
    return value


def _no_unknown(data, allowed, path):
    unknown = sorted(set(data) - set(allowed))
    if unknown:
        where = f"{path}." if path else ""
        raise MissionError(f"{where}{unknown[0]}: unknown key (allowed: {sorted(allowed)})")


_LIMIT_KEYS = {
    "alpha_max": ("deg", False), "alpha_min": ("deg", False), "beta_max": ("deg", True),
    "thrust_min": ("N", False), "thrust_max": ("N", True), "bank_max": ("deg", True),
    "deflection_max": ("deg", True), "yaw_torque_max": ("N m", True),
}


def mission_from_dict(data, source="mission"):
    """Validate a mission given as a dict (the YAML layout) and build it.

    Raises
    ------
    MissionError
        Naming the first invalid field.
    """
    data = _mapping(data, source)
    _no_unknown(data, ["name", "inlet", "outlet", "targets", "altitude", "equal_end_speeds",
                       "limits", "terrain", "vehicle"], "")
    for key in ("inlet", "outlet", "targets"):
        if key not in data:
            raise MissionError(f"{key}: missing (required)")
    name = str(data.get("name", "mission"))
    inlet = _vector(data["inlet"], "inlet", 3)
    outlet = _vector(data["outlet"], "outlet", 3)
    if not isinstance(data["targets"], list):
        raise MissionError(f"targets: expected a list, got {data['targets']!r}")
    targets = []
    for i, entry in enumerate(data["targets"]):
        path = f"targets[{i}]"
        entry = _mapping(entry, path)
        _no_unknown(entry, ["position", "radius"], path)
        if "position" not in entry:
            raise MissionError(f"{path}.position: missing (required)")
        targets.append(Target(_vector(entry["position"], f"{path}.position", 3),
                              _number(entry.get("radius", 0.0), f"{path}.radius",
                                      nonnegative=True)))
    alt = _mapping(data.get("altitude", {}), "altitude")
    _no_unknown(alt, ["min", "max"], "altitude")
    # the ground is at z = 0: a band reaching below it cannot be flown
    alt_min = _number(alt.get("min", 1.0), "altitude.min", nonnegative=True)
    alt_max = _number(alt.get("max", 50.0), "altitude.max")
    if alt_max <= alt_min:
        raise MissionError(f"altitude.max: must exceed altitude.min ({alt_min}), got {alt_max}")
    equal = data.get("equal_end_speeds", True)
    if not isinstance(equal, bool):
        raise MissionError(f"equal_end_speeds: expected true or false, got {equal!r}")

    lim = _mapping(data.get("limits", {}), "limits")
    _no_unknown(lim, _LIMIT_KEYS, "limits")
    defaults = Limits()
    values = {}
    for key, (unit, positive) in _LIMIT_KEYS.items():
        if key in lim:
            v = _number(lim[key], f"limits.{key}", positive=positive)
            values[key] = math.radians(v) if unit == "deg" else v
        else:
            values[key] = getattr(defaults, key)
    if values["alpha_min"] >= values["alpha_max"]:
        raise MissionError("limits.alpha_min: must be below limits.alpha_max")
    if values["thrust_min"] >= values["thrust_max"] or values["thrust_min"] < 0:
        raise MissionError("limits.thrust_min: must be >= 0 and below limits.thrust_max")
    if values["bank_max"] >= math.radians(89.0):
        raise MissionError("limits.bank_max: must be below 89 deg (the ZXY attitude is "
                           "singular at 90 deg)")
    limits = Limits(**values)

    ridges, clearance = [], 0.0
    if "terrain" in data and data["terrain"] is not None:
        ter = _mapping(data["terrain"], "terrain")
        _no_unknown(ter, ["clearance", "ridges"], "terrain")
        clearance = _number(ter.get("clearance", 0.0), "terrain.clearance", nonnegative=True)
        for i, r in enumerate(ter.get("ridges", []) or []):
            path = f"terrain.ridges[{i}]"
            r = _mapping(r, path)
            _no_unknown(r, ["start", "end", "height", "width"], path)
            for key in ("start", "end", "height", "width"):
                if key not in r:
                    raise MissionError(f"{path}.{key}: missing (required)")
            ridges.append(Ridge(_vector(r["start"], f"{path}.start", 2),
                                _vector(r["end"], f"{path}.end", 2),
                                _number(r["height"], f"{path}.height", nonnegative=True),
                                _number(r["width"], f"{path}.width", positive=True)))

    veh = _mapping(data.get("vehicle", {}), "vehicle")
    _no_unknown(veh, ["mass", "Ixx", "Iyy", "Izz", "inertia", "kT", "g"], "vehicle")
    vkw = {key: _number(value, f"vehicle.{key}", positive=True) for key, value in veh.items()
           if key != "inertia"}
    model = veh.get("inertia", "paper")
    if model not in INERTIA_MODELS:
        raise MissionError(f"vehicle.inertia: expected one of {list(INERTIA_MODELS)}, "
                           f"got {model!r}")
    given = [key for key in ("Ixx", "Iyy", "Izz") if key in vkw]
    if "inertia" in veh and given:
        raise MissionError(f"vehicle.{given[0]}: give the inertias or vehicle.inertia "
                           f"({model!r}), not both")
    try:
        vehicle = Vehicle.from_inertia_model(model, **vkw) if not given else Vehicle(**vkw)
    except ValueError as exc:
        raise MissionError(str(exc)) from None

    mission = Mission(name=name, inlet=inlet, outlet=outlet, targets=tuple(targets),
                      altitude_min=alt_min, altitude_max=alt_max, equal_end_speeds=equal,
                      limits=limits, ridges=tuple(ridges), clearance=clearance,
                      vehicle=vehicle)
    _check_geometry(mission)
    return mission


def _check_geometry(m):
    points = [("inlet", m.inlet), ("outlet", m.outlet)] + [
        (f"targets[{i}].position", t.position) for i, t in enumerate(m.targets)]
    for path, p in points:
        floor = m.altitude_min + (m.terrain(p[0], p[1]) + m.clearance if m.ridges else 0.0)
        if not floor <= p[2] <= m.altitude_max:
            raise MissionError(
                f"{path}: altitude {p[2]} m outside the allowed band [{floor:.3g}, "
                f"{m.altitude_max:.3g}] m (ground, terrain clearance and ceiling)")
    wps = m.waypoints
    order = ["inlet"] + [f"targets[{i}].position" for i in range(len(m.targets))] + ["outlet"]
    for i in range(1, len(wps)):
        if np.linalg.norm(wps[i] - wps[i - 1]) < 1e-6:
            raise MissionError(f"{order[i]}: coincides with the previous waypoint")
    # a target listed twice would be surveyed twice: almost surely a typo
    for i, a in enumerate(m.targets):
        for j in range(i + 1, len(m.targets)):
            if np.linalg.norm(np.subtract(a.position, m.targets[j].position)) < 1e-6:
                raise MissionError(f"targets[{j}].position: duplicates targets[{i}] "
                                   f"({list(a.position)})")


def load_mission(source=None):
    """Load and validate a mission.

    Parameters
    ----------
    source : None, str, path, dict or Mission
        None: the package's ``survey.yaml``; a path to a YAML file; a dict; or a
        Mission (returned as is).

    Returns
    -------
    Mission
    """
    if isinstance(source, Mission):
        return source
    if isinstance(source, dict):
        return mission_from_dict(source)
    if source is None:
        text = importlib.resources.files("uas_codesign_mdao").joinpath(
            "missions/survey.yaml").read_text()
        label = "survey.yaml"
    else:
        path = pathlib.Path(source)
        try:
            text = path.read_text()
        except OSError as exc:
            raise MissionError(f"cannot read mission file {str(path)!r}: {exc.strerror}") from None
        except UnicodeDecodeError:
            raise MissionError(f"mission file {str(path)!r} is not text") from None
        label = str(path)
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark is not None else ""
        raise MissionError(f"mission file {label!r} is not valid YAML{where}") from None
    return mission_from_dict(data, label)


#: Name under which :func:`suite_missions` lists the packaged survey (``missions/survey.yaml``,
#: the one file, not a copy: the suite cannot drift from the default mission).
SUITE_SURVEY = "survey"


def suite_missions():
    """The mission suite: every ``missions/suite/*.yaml`` and the packaged survey.

    Returns
    -------
    dict
        ``{name: path}`` sorted by name (the file name without ``.yaml``; the packaged
        ``missions/survey.yaml`` as :data:`SUITE_SURVEY`), paths as strings that
        :func:`~uas_codesign_mdao.flight.load_mission` reads.
    """
    root = pathlib.Path(str(importlib.resources.files("uas_codesign_mdao"))) / "missions"
    paths = {p.stem: p for p in (root / "suite").glob("*.yaml")}
    if SUITE_SURVEY in paths:
        raise RuntimeError(f"missions/suite/{SUITE_SURVEY}.yaml would shadow the packaged "
                           f"survey; rename it")
    paths[SUITE_SURVEY] = root / "survey.yaml"
    return {name: str(paths[name]) for name in sorted(paths)}
