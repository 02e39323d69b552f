"""The paper's problems assembled from the components and the driver.

* :func:`build_codesign_problem`: the nested multi-objective co-design of eq. 1 and
  section IV: AeroGroup (geometry -> lattice -> coefficients -> stability), then a
  ParallelGroup of two TrajectoryComps (efficiency and effectiveness), driven by the
  MultiObjectiveBayesianDriver: minimize J_energy (efficiency run) and J_time
  (effectiveness run) subject to Cm_alpha < 0 and Cn_beta > 0.
* :func:`build_sequential_problem`: the traditional sequential approach of the paper's
  Fig. 1: the airframe optimized alone for a static objective (maximum L/D at the
  cruise point, subject to the same stability constraints) by ScipyOptimizeDriver,
  whose one design then gets its trajectory optimizations.
"""

import dataclasses
import hashlib
import json

import numpy as np
import openmdao.api as om

from .aero import DESIGN_BOUNDS, NAMED_DESIGNS
from .components import AeroGroup, TrajectoryComp
from .drivers import MultiObjectiveBayesianDriver
from .flight.mission import load_mission

#: design variables: name -> units at the interface (paper's bounds in DESIGN_BOUNDS)
DESIGN_UNITS = {"taper": None, "sweep_le": "deg", "twist_tip": "deg", "control_fraction": None}
#: stability margins imposed as Cm_alpha <= -margin, Cn_beta >= margin [1/rad]
STABILITY_MARGIN = 1e-3
#: outputs recorded with every case (scalars only: the mesh stays out of the database)
RECORDED = ["kL", "kD", "k_l", "k_m", "k_n", "Cm_alpha", "Cn_beta", "static_margin", "CL",
            "CDi", "trajectories.*"]
#: not recorded: the trajectory solutions carried between designs (the ledger has them)
NOT_RECORDED = ["*.optimum", "*.initial_guess"]
#: the paper's surrogate kernel and acquisition seeding, which the co-design keeps
#: (the driver's defaults differ: docs/departures.md, section 19)
PAPER_DRIVER_OPTIONS = {"corr": "matern52", "front_candidates": 0}
#: warm starts across designs (driver option warm_start): each trajectory component's
#: optimum starts the same component's solve of the designs proposed later
WARM_START = {f"trajectories.{objective}.initial_guess": f"trajectories.{objective}.optimum"
              for objective in ("effectiveness", "efficiency")}


def _aero(prob, coefficient_model, calibration, lattice):
    options = dict(coefficient_model=coefficient_model, calibration=calibration)
    if lattice is not None:
        options.update(num_chordwise=lattice[0], num_spanwise=lattice[1])
    return prob.model.add_subsystem("aero", AeroGroup(**options), promotes=["*"])


def _design_variables(model, names=tuple(DESIGN_UNITS)):
    for name in names:
        units = DESIGN_UNITS[name]
        lower, upper = DESIGN_BOUNDS[name]
        model.add_design_var(name, lower=lower, upper=upper, units=units)


def _stability(model):
    model.add_constraint("Cm_alpha", upper=-STABILITY_MARGIN, units="1/rad")
    model.add_constraint("Cn_beta", lower=STABILITY_MARGIN, units="1/rad")


def trajectory_settings(objective, trajectory_options=None):
    """The co-design's TrajectoryOptimizer options for one objective.

    ``trajectory_options`` (the user's) win over the co-design's own defaults.
    """
    options = dict(trajectory_options or {})
    # a normal solve takes 30-85 iterations (0.3-3 s); a start that wanders is cut
    # at 200 and the fallback starts take over (TrajectoryOptimizer's fallback).
    # An iteration cap, not a wall-time one, keeps runs deterministic on any
    # machine; the time cap is only a safety net
    options.setdefault("max_iter", 200)
    options.setdefault("max_time", 60.0)
    if objective == "efficiency":
        # measured on the co-design DoE: 68-85 iterations from the effectiveness
        # optimum on every design, against 42-500 (and failures) from the guess
        options.setdefault("warmup", "effectiveness")
    return options


def _trajectories(model, mission, trajectory_options):
    par = model.add_subsystem("trajectories", om.ParallelGroup(),
                              promotes_inputs=["kL", "kD", "k_l", "k_m", "k_n"])
    # effectiveness first: the efficiency solve then starts from its optimum (cached)
    for objective in ("effectiveness", "efficiency"):
        options = trajectory_settings(objective, trajectory_options)
        par.add_subsystem(objective, TrajectoryComp(
            objective=objective, mission=mission, trajectory_options=options),
            promotes_inputs=["kL", "kD", "k_l", "k_m", "k_n"])
    model.promotes("trajectories", outputs=[("efficiency.J_energy", "J_energy"),
                                            ("effectiveness.J_time", "J_time")])
    return par


def mission_record(mission=None):
    """The mission as the code reads it (every default filled in), and its SHA-256.

    Parameters
    ----------
    mission : None, path, dict or Mission
        As :func:`build_codesign_problem` takes it.

    Returns
    -------
    record : dict
        The validated :class:`Mission` as plain JSON values (SI units, angles in rad).
    sha256 : str
        Hash of the record's canonical JSON (sorted keys): equal for equal missions,
        whatever the file's layout, comments or key order.
    """
    m = load_mission(mission)
    record = json.loads(json.dumps(dataclasses.asdict(m),
                                   default=lambda value: np.asarray(value).tolist()))
    text = json.dumps(record, sort_keys=True, separators=(",", ":"))
    return record, hashlib.sha256(text.encode()).hexdigest()


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return repr(value)


def ledger_metadata(mission=None, coefficient_model="paper", calibration=None,
                    trajectory_options=None, lattice=None):
    """What a resumed co-design ledger must match beyond the driver's own settings.

    The mission's content (hash of :func:`mission_record`), the coefficient model and
    calibration, the trajectory options and the lattice: the driver folds it into its
    ledger signature (option ``ledger_metadata``), so ``restart_from`` refuses a ledger
    written for another mission or other model settings.
    """
    return {"mission_sha256": mission_record(mission)[1],
            "coefficient_model": coefficient_model, "calibration": calibration,
            "trajectory_options": _jsonable(dict(trajectory_options or {})),
            "lattice": list(lattice) if lattice is not None else None}


def build_codesign_problem(mission=None, coefficient_model="paper", calibration=None,
                           driver_options=None, recorder=None, trajectory_options=None,
                           lattice=None, warm_start=True):
    """The nested multi-objective co-design problem (paper eq. 1, section IV).

    Parameters
    ----------
    mission : None, path, dict or Mission
        The survey mission (None: the paper's, ``missions/survey.yaml``).
    coefficient_model : {'paper', 'vlm'}
        How the torque coefficients are obtained (see ``AeroCoefficientsComp``).
    calibration : None or 'paper'
    driver_options : dict, optional
        MultiObjectiveBayesianDriver options (``n_initial``, ``max_infill``, ``seed``,
        ``ledger_file``, ...), over ``PAPER_DRIVER_OPTIONS`` (the paper's kernel and
        acquisition seeding, where the driver's own defaults differ). Its
        ``ledger_metadata`` gets :func:`ledger_metadata` (the mission and model
        settings a resume must match) added.
    recorder : None, str or CaseRecorder
        A SqliteRecorder file name (or a recorder) attached to the driver; it records
        the design variables, objectives, constraints and the scalars in ``RECORDED``.
    trajectory_options : dict, optional
        TrajectoryOptimizer options for both trajectory components.
    lattice : (int, int), optional
        Chordwise and spanwise panels (default: AeroGroup's).
    warm_start : bool
        Start each design's trajectory optimizations from the optimum of the nearest
        design evaluated before it was proposed (the driver's ``warm_start`` option,
        ``WARM_START``); False: every design starts cold, as the paper's runs.

    Returns
    -------
    om.Problem
        Set up, the default design loaded.
    """
    prob = om.Problem(reports=False)
    _aero(prob, coefficient_model, calibration, lattice)
    _trajectories(prob.model, mission, trajectory_options)
    _design_variables(prob.model)
    prob.model.add_objective("J_energy", units="N*s")
    prob.model.add_objective("J_time", units="s")
    _stability(prob.model)
    options = {**PAPER_DRIVER_OPTIONS, **(driver_options or {})}
    options["ledger_metadata"] = {
        **ledger_metadata(mission, coefficient_model, calibration, trajectory_options, lattice),
        **(options.get("ledger_metadata") or {})}
    if warm_start:
        options.setdefault("warm_start", dict(WARM_START))
    prob.driver = MultiObjectiveBayesianDriver(**options)
    _attach(prob.driver, recorder)
    prob.setup()
    set_design(prob, NAMED_DESIGNS["default"])
    return prob


def build_sequential_problem(coefficient_model="paper", calibration=None, recorder=None,
                             lattice=None, cd0=0.012, maxiter=50):
    """The sequential baseline (paper Fig. 1), first step: the airframe alone.

    Maximizes the cruise lift-to-drag ratio ``L/D = CL / (CD0 + CDi)`` at the
    cruise angle of attack (6 deg) over the same design variables and bounds, subject
    to the same stability constraints, with SLSQP (analytic / complex-step partials).
    ``CD0`` (profile and body drag) is an assumption: the lattice gives induced drag
    only. The elevon fraction is not a design variable of this step: at zero
    deflection it changes neither L/D nor the stability derivatives, so it stays at the
    default design's 0.7 (a static airframe study has no way to size the elevon). The
    trajectories of the resulting design are then optimized with
    :func:`trajectories_of` (the second step).

    Returns
    -------
    om.Problem
        Set up, starting from the default design.
    """
    prob = om.Problem(reports=False)
    _aero(prob, coefficient_model, calibration, lattice)
    prob.model.add_subsystem("cruise", om.ExecComp("LD = CL / (CD0 + CDi)", CD0=cd0),
                             promotes=["*"])
    # control_fraction has no effect on L/D or stability (no deflection at cruise)
    _design_variables(prob.model, ("taper", "sweep_le", "twist_tip"))
    prob.model.add_objective("LD", scaler=-1.0)
    _stability(prob.model)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=maxiter, tol=1e-8,
                                         disp=False)
    _attach(prob.driver, recorder)
    prob.setup(force_alloc_complex=True)
    set_design(prob, NAMED_DESIGNS["default"])
    return prob


def attach_recorder(driver, recorder):
    """Record the driver's cases (design variables, responses, ``RECORDED``) in ``recorder``.

    A recorder added after ``setup`` starts at the next ``final_setup`` (``run_driver``).
    """
    _attach(driver, recorder)


def _attach(driver, recorder):
    if recorder is None:
        return
    if isinstance(recorder, str) or hasattr(recorder, "__fspath__"):
        recorder = om.SqliteRecorder(str(recorder))
    driver.add_recorder(recorder)
    driver.recording_options["includes"] = list(RECORDED)
    driver.recording_options["excludes"] = list(NOT_RECORDED)
    driver.recording_options["record_desvars"] = True
    driver.recording_options["record_objectives"] = True
    driver.recording_options["record_constraints"] = True


def set_design(prob, design):
    """Set taper, sweep_le [deg], twist_tip [deg], control_fraction on a problem.

    A design that also carries ``x_cg`` [m] sets the centre of gravity; otherwise the
    CG keeps its value (0.13 m, the CG rule, unless the user set another).
    """
    for name, units in DESIGN_UNITS.items():
        prob.set_val(name, float(design[name]), units=units)
    if "x_cg" in design:
        prob.set_val("x_cg", float(design["x_cg"]), units="m")


def design_of(prob):
    """The current design variables of a problem, in the interface units."""
    return {name: float(prob.get_val(name, units=units)[0]) for name, units in
            DESIGN_UNITS.items()}


def evaluate_design(design, mission=None, coefficient_model="paper", calibration=None,
                    trajectory_options=None, lattice=None, initial_guess=None):
    """Aero chain and both trajectory optimizations of one design.

    ``initial_guess`` maps 'efficiency' and 'effectiveness' to a trajectory
    component's ``optimum`` (e.g. this design's, from a study's ledger) to start from;
    the cold start otherwise.

    Returns
    -------
    dict
        The design, J_energy [N s], J_time [s], Cm_alpha, Cn_beta [1/rad], the
        coefficients, and the two TrajectoryResult objects (``'efficiency_result'``,
        ``'effectiveness_result'``); ``success`` False (with ``message``) when a
        trajectory optimization failed.
    """
    # one process's problem even under mpirun (a report runs on rank 0 alone)
    from openmdao.utils.mpi import MPI

    prob = om.Problem(comm=MPI.COMM_SELF if MPI else None, reports=False)
    _aero(prob, coefficient_model, calibration, lattice)
    par = _trajectories(prob.model, mission, trajectory_options)
    prob.setup()
    set_design(prob, design)
    for objective, state in (initial_guess or {}).items():
        prob.set_val(f"trajectories.{objective}.initial_guess", state)
    out = dict(design=dict(design), success=True, message="")
    try:
        prob.run_model()
    except om.AnalysisError as exc:
        out.update(success=False, message=str(exc))
    for name in ("Cm_alpha", "Cn_beta", "kL", "kD", "k_l", "k_m", "k_n"):
        out[name] = float(prob.get_val(name)[0])
    if out["success"]:
        out["J_energy"] = float(prob.get_val("J_energy")[0])
        out["J_time"] = float(prob.get_val("J_time")[0])
        for objective in ("efficiency", "effectiveness"):
            out[f"{objective}_result"] = getattr(par, objective).last_result
    else:
        out["J_energy"] = out["J_time"] = np.nan
    return out
