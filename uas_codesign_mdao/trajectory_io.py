"""Trajectory files: a sampled TrajectoryResult as CSV and JSON, and their reader.

No OpenMDAO here: a script or a spreadsheet user reads these files without the model.

Both files hold the same columns (:data:`COLUMNS`), sampled at ``num_samples`` times
spaced uniformly over ``[0, T_f]`` with :meth:`TrajectoryResult.sample`, angles in deg:

* ``<stem>.csv``: one header line ``time [s],x [m],...`` then one row per sample; every
  number written with Python's ``repr`` (the shortest text that reads back to the same
  float), so nothing is lost to formatting;
* ``<stem>.json``: ``{"format", "version", "columns": [{name, unit, description}],
  "data": {name: [...]}, "metadata": {...}}``; the metadata carry the objective, the
  solver's verdict, the objective values, the design coefficients k, the target times,
  the B-spline coefficients of the flat outputs (the trajectory itself), the mission (in
  the mission-file layout, so ``load_mission(meta["mission"])`` rebuilds it) and the
  settings of the solve. Non-finite numbers are written as ``null``.

:func:`read_trajectory` reads either file back into a :class:`TrajectoryTable`, whose
:meth:`~TrajectoryTable.as_sample` gives the arrays in ``sample()``'s own layout and units
(SI, rad).
"""

import csv
import json
import math
import pathlib
import re
from dataclasses import dataclass, field

import numpy as np

from .flight.dynamics import COEFFICIENT_NAMES
from .flight.mission import load_mission

#: JSON ``format`` tag and layout version
FORMAT = "uas-codesign-trajectory"
VERSION = 1

#: name, unit, description, sample() key, column of that key (None: 1-D), angle (rad -> deg)
_LAYOUT = (
    ("time", "s", "time since the inlet", None, None, False),
    ("x", "m", "position, world frame (x, y horizontal)", "position", 0, False),
    ("y", "m", "position, world frame", "position", 1, False),
    ("z", "m", "altitude (z up, the ground at 0)", "position", 2, False),
    ("psi", "deg", "heading (ZXY Euler angles)", "attitude", 0, True),
    ("phi", "deg", "bank", "attitude", 1, True),
    ("theta", "deg", "pitch", "attitude", 2, True),
    ("vx", "m/s", "velocity, world frame", "velocity", 0, False),
    ("vy", "m/s", "velocity, world frame", "velocity", 1, False),
    ("vz", "m/s", "velocity, world frame (climb rate)", "velocity", 2, False),
    ("wx", "deg/s", "body rate about the body x axis", "body_rates", 0, True),
    ("wy", "deg/s", "body rate about the body y axis", "body_rates", 1, True),
    ("wz", "deg/s", "body rate about the body z axis", "body_rates", 2, True),
    ("speed", "m/s", "airspeed |v| (no wind)", "speed", None, False),
    ("alpha", "deg", "angle of attack", "alpha", None, True),
    ("beta", "deg", "sideslip", "beta", None, True),
    ("thrust", "N", "rotor thrust", "thrust", None, False),
    ("omega", "rad/s", "rotor speed", "omega", None, False),
    ("delta1", "deg", "elevon 1 deflection", "delta1", None, True),
    ("delta2", "deg", "elevon 2 deflection", "delta2", None, True),
    ("r_z", "N m", "virtual yaw torque r_z", "yaw_torque", None, False),
)

#: the columns of both files: (name, unit, description)
COLUMNS = tuple((name, unit, desc) for name, unit, desc, *_ in _LAYOUT)
#: the CSV header cells, ``"name [unit]"``
HEADER = tuple(f"{name} [{unit}]" for name, unit, _ in COLUMNS)

_HEADER_CELL = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\[([^\]]*)\]\s*$")


def sample_columns(result, num_samples=201):
    """The file columns of a result, sampled uniformly over its flight.

    Parameters
    ----------
    result : TrajectoryResult
    num_samples : int
        Samples, both ends included (>= 2).

    Returns
    -------
    dict of name -> ndarray (num_samples,)
        In the units of :data:`COLUMNS` (angles in deg).
    """
    if isinstance(num_samples, bool) or not isinstance(num_samples, (int, np.integer)) \
            or num_samples < 2:
        raise ValueError(f"num_samples must be an integer >= 2; got {num_samples!r}")
    t = np.linspace(0.0, float(result.flight_time), int(num_samples))
    return columns_from_sample(t, result.sample(t))


def columns_from_sample(t, sample):
    """Map ``sample()``'s dict (SI, rad) at times t onto the file columns (angles in deg)."""
    out = {}
    for name, _, _, key, col, angle in _LAYOUT:
        values = np.asarray(t if key is None else sample[key], dtype=float)
        if col is not None:
            values = values[:, col]
        out[name] = np.degrees(values) if angle else values.copy()
    return out


def _finite_or_none(value):
    value = float(value)
    return value if math.isfinite(value) else None


def _plain(value):
    """JSON-ready copy: numpy scalars and arrays to Python, non-finite floats to None."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return _finite_or_none(value)
    if value is None or isinstance(value, str):
        return value
    return repr(value)


def mission_layout(mission):
    """A mission as the mission-file layout (deg, N, N m): ``load_mission`` of it rebuilds it.

    Parameters
    ----------
    mission : Mission, dict, path or None

    Returns
    -------
    dict
    """
    m = load_mission(mission)
    lim = m.limits

    def deg(value):
        # 12 digits: a limit given as 15 deg reads back as radians(15.0) exactly
        return float(f"{math.degrees(value):.12g}")

    data = {
        "name": m.name,
        "inlet": list(m.inlet),
        "outlet": list(m.outlet),
        "targets": [{"position": list(t.position), "radius": t.radius} for t in m.targets],
        "altitude": {"min": m.altitude_min, "max": m.altitude_max},
        "equal_end_speeds": m.equal_end_speeds,
        "limits": {"alpha_max": deg(lim.alpha_max), "alpha_min": deg(lim.alpha_min),
                   "beta_max": deg(lim.beta_max), "thrust_min": lim.thrust_min,
                   "thrust_max": lim.thrust_max, "bank_max": deg(lim.bank_max),
                   "deflection_max": deg(lim.deflection_max),
                   "yaw_torque_max": lim.yaw_torque_max},
        "vehicle": {"mass": m.vehicle.mass, "Ixx": m.vehicle.Ixx, "Iyy": m.vehicle.Iyy,
                    "Izz": m.vehicle.Izz, "kT": m.vehicle.kT, "g": m.vehicle.g},
    }
    if m.ridges:
        data["terrain"] = {"clearance": m.clearance,
                           "ridges": [{"start": list(r.start), "end": list(r.end),
                                       "height": r.height, "width": r.width}
                                      for r in m.ridges]}
    return data


#: check() keys whose violation is an angle [rad], written in deg
_ANGLE_CHECKS = ("alpha", "beta", "bank", "deflection")


def result_metadata(result, mission=None, settings=None, extra=None, num_check_points=1001):
    """The JSON metadata of a result.

    Parameters
    ----------
    result : TrajectoryResult
    mission : Mission, dict, path or None
        The mission it flew (None: the packaged survey).
    settings : dict, optional
        The solver settings used (``TrajectoryOptimizer`` options).
    extra : dict, optional
        Anything else to record (the design, the coefficient model, ...).
    num_check_points : int
        Points of :meth:`TrajectoryResult.check` recorded as ``limit_violations``.

    Returns
    -------
    dict
        Plain JSON values; angles in deg.
    """
    k = np.asarray(result.design_coefficients, dtype=float).ravel()
    maxima = {name: (math.degrees(v) if name in _ANGLE_CHECKS else v)
              for name, v in result.maxima.items()}
    check = {name: (math.degrees(v) if name in _ANGLE_CHECKS else v)
             for name, v in result.check(num_check_points).items()}
    meta = {
        "objective": result.objective,
        "success": bool(result.success),
        "message": str(result.message),
        "flight_time": result.flight_time,
        "J_time": result.flight_time,
        "J_energy": result.J_energy,
        "J_omega2": result.J_omega2,
        "objective_value": result.objective_value,
        "iterations": result.iterations,
        "solve_time": result.solve_time,
        "guess_source": result.guess_source,
        # the flight core's coefficients: kL, kD [kg/m], k_l, k_m, k_n [kg], alpha_0 [rad]
        "design_coefficients": dict(zip(COEFFICIENT_NAMES, k)),
        "target_times": np.asarray(result.target_times, dtype=float).ravel(),
        # the trajectory itself, not only its samples: s(tau) = B(tau) C with the
        # basis of settings (degree, num_breakpoints, tau_end), tau = tau_end t / T_f
        "spline_coefficients": {
            "outputs": ["x [m]", "y [m]", "z [m]", "psi [rad]"],
            "values": np.asarray(result.coefficients, dtype=float),
            "tau_targets": np.asarray(result.tau_targets, dtype=float).ravel()},
        "maxima": maxima,
        "limit_violations": check,
        "limit_violations_points": int(num_check_points),
        "mission_name": load_mission(mission).name,
        "mission": mission_layout(mission),
        "settings": dict(settings or {}),
    }
    meta.update(extra or {})
    return _plain(meta)


def write_trajectory(result, stem, mission=None, num_samples=201, settings=None, extra=None):
    """Write ``<stem>.csv`` and ``<stem>.json`` of a result.

    Parameters
    ----------
    result : TrajectoryResult
    stem : str or path
        Path without suffix (``out/trajectory_efficiency``).
    mission : Mission, dict, path or None
        The mission the result flew (for the metadata).
    num_samples : int
        Rows, uniformly spaced over ``[0, T_f]``, both ends included.
    settings, extra : dict, optional
        See :func:`result_metadata`.

    Returns
    -------
    (pathlib.Path, pathlib.Path)
        The CSV and JSON paths.
    """
    stem = pathlib.Path(stem)
    cols = sample_columns(result, num_samples)
    meta = result_metadata(result, mission, settings, extra)
    meta["num_samples"] = int(num_samples)
    csv_path, json_path = stem.with_suffix(".csv"), stem.with_suffix(".json")
    rows = np.column_stack([cols[name] for name, _, _ in COLUMNS])
    with open(csv_path, "w", newline="") as fh:
        fh.write(",".join(HEADER) + "\n")
        for row in rows:
            fh.write(",".join(repr(float(v)) for v in row) + "\n")
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "columns": [{"name": n, "unit": u, "description": d} for n, u, d in COLUMNS],
        "data": {name: [_finite_or_none(v) for v in cols[name]] for name, _, _ in COLUMNS},
        "metadata": meta,
    }
    with open(json_path, "w") as fh:
        json.dump(payload, fh, indent=1, allow_nan=False)
        fh.write("\n")
    return csv_path, json_path


@dataclass
class TrajectoryTable:
    """A trajectory read back from its CSV or JSON file.

    Attributes
    ----------
    columns : dict of name -> ndarray
        In the file's units (:data:`COLUMNS`: angles in deg).
    units : dict of name -> str
    metadata : dict
        The JSON's metadata (empty for a CSV).
    """

    columns: dict
    units: dict
    metadata: dict = field(default_factory=dict)

    def __getitem__(self, name):
        return self.columns[name]

    @property
    def time(self):
        """Sample times [s]."""
        return self.columns["time"]

    def as_sample(self):
        """The columns in :meth:`TrajectoryResult.sample`'s layout and units (SI, rad).

        Returns
        -------
        dict
            ``position``, ``attitude``, ``velocity``, ``body_rates`` (n, 3) and the 1-D
            arrays, as ``sample()`` returns them at :attr:`time`.
        """
        parts = {}
        for name, _, _, key, col, angle in _LAYOUT:
            if key is None:
                continue
            values = self.columns[name]
            values = np.radians(values) if angle else values.copy()
            if col is None:
                parts[key] = values
            else:
                parts.setdefault(key, {})[col] = values
        return {key: (np.column_stack([v[i] for i in sorted(v)]) if isinstance(v, dict)
                      else v) for key, v in parts.items()}


def _check_columns(names, units, source):
    expected = [name for name, _, _ in COLUMNS]
    if list(names) != expected:
        raise ValueError(f"{source}: not a trajectory file of this package (columns "
                         f"{list(names)}; expected {expected})")
    for name, unit, _ in COLUMNS:
        if units[name] != unit:
            raise ValueError(f"{source}: column {name!r} is in {units[name]!r}, "
                             f"expected {unit!r}")


def read_trajectory(path):
    """Read a trajectory CSV or JSON file written by :func:`write_trajectory`.

    Parameters
    ----------
    path : str or path
        ``.csv`` or ``.json``.

    Returns
    -------
    TrajectoryTable

    Raises
    ------
    ValueError
        The file is not one of these (wrong columns or units, unknown suffix).
    """
    path = pathlib.Path(path)
    source = str(path)
    if path.suffix.lower() == ".json":
        with open(path) as fh:
            payload = json.load(fh)
        if not isinstance(payload, dict) or payload.get("format") != FORMAT:
            raise ValueError(f"{source}: not a {FORMAT} JSON file")
        if payload.get("version") != VERSION:
            raise ValueError(f"{source}: layout version {payload.get('version')!r}; this "
                             f"reader knows version {VERSION}")
        names = [c["name"] for c in payload["columns"]]
        units = {c["name"]: c["unit"] for c in payload["columns"]}
        _check_columns(names, units, source)
        columns = {name: np.array([np.nan if v is None else v for v in payload["data"][name]],
                                  dtype=float) for name in names}
        return TrajectoryTable(columns, units, payload.get("metadata", {}))
    if path.suffix.lower() == ".csv":
        with open(path, newline="") as fh:
            rows = list(csv.reader(fh))
        if not rows:
            raise ValueError(f"{source}: empty file")
        names, units = [], {}
        for cell in rows[0]:
            match = _HEADER_CELL.match(cell)
            if match is None:
                raise ValueError(f"{source}: header cell {cell!r} is not 'name [unit]'")
            names.append(match.group(1))
            units[match.group(1)] = match.group(2)
        _check_columns(names, units, source)
        data = np.array([[float(v) for v in row] for row in rows[1:] if row],
                        dtype=float).reshape(-1, len(names))
        return TrajectoryTable({name: data[:, i].copy() for i, name in enumerate(names)},
                               units)
    raise ValueError(f"{source}: expected a .csv or .json trajectory file")
