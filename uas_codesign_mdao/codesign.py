"""The paper's problems assembled from the components and the driver.

* :func:`build_codesign_problem`: the nested multi-objective co-design of eq. 1 and
  section IV: AeroGroup (geometry -> lattice and profile drag -> flat-model
  coefficients -> level flight; the lattice's Cm_alpha and Cn_beta are the stability
  constraints), then the two TrajectoryComps (effectiveness, then efficiency, whose
  warm-up starts from the effectiveness optimum by a connection; a ParallelGroup of the
  two when the warm-up is off and they are independent), driven by the
  MultiObjectiveBayesianDriver: minimize J_energy
  (efficiency run) and J_time (effectiveness run) subject to Cm_alpha < 0 and
  Cn_beta > 0.
* :func:`build_sequential_problem`: the traditional sequential approach of the paper's
  Fig. 1: the airframe optimized alone for a static objective (the flat model's L/D in
  level flight at the cruise speed, the same aircraft the trajectories fly, subject to
  the same stability constraints) by ScipyOptimizeDriver, whose one design then gets
  its trajectory optimizations.

The aircraft model's settings (``coefficient_model``, ``drag_model``, ``cd0``,
``zero_lift_angle``, ``leading_edge_suction``, ``calibration``, ``lattice``) are the
same keywords everywhere here (:data:`AERO_SETTINGS` holds their defaults); the aero
chain's outputs carry them to the trajectories (the coefficients, ``suction`` among
them), so both fly one aircraft.
"""

import dataclasses
import hashlib
import json
import types
import warnings

import numpy as np
import openmdao.api as om
from openmdao.core.system import System

from .aero import DESIGN_BOUNDS, DESIGN_UNITS, NAMED_DESIGNS
from .components import AeroGroup, ProfileDragComp, TrajectoryComp
from .drivers import MultiObjectiveBayesianDriver
from .flight.dynamics import COEFFICIENT_NAMES
from .flight.mission import load_mission
from .flight.performance import CRUISE_SPEED, FlatPerformance, sanity_findings
from .spec import (
    OBJECTIVES,
    PAPER_DRIVER_OPTIONS,  # noqa: F401  (the co-design's, re-exported)
    RUNTIME_DRIVER_OPTIONS,
    AeroSpec,
    CodesignSpec,
    DriverSpec,
    ExecutionSpec,
    TrajectorySpec,
    trajectory_settings,  # noqa: F401  (the co-design's, re-exported)
)

#: stability margins imposed as Cm_alpha <= -margin, Cn_beta >= margin [1/rad]
STABILITY_MARGIN = 1e-3
#: outputs recorded with every case (scalars only: the mesh stays out of the database)
RECORDED = [*COEFFICIENT_NAMES, "Cm_alpha", "Cn_beta", "static_margin", "CL", "CDi", "CD0",
            "LD_cruise", "LD_max", "alpha_trim", "thrust_cruise", "trajectories.*"]
#: the aircraft model's settings and their defaults (keywords of every builder here):
#: :class:`~uas_codesign_mdao.spec.AeroSpec`'s fields
AERO_SETTINGS = types.MappingProxyType(AeroSpec().as_dict())
#: the flat model's level flight, reported per design (FlatPerformanceComp's outputs)
PERFORMANCE = ("CD0", "alpha_trim", "LD_cruise", "thrust_cruise", "LD_max", "alpha_LD_max",
               "speed_LD_max")

#: not recorded: the trajectory solutions carried between designs (the ledger has them)
NOT_RECORDED = ["*.optimum", "*.initial_guess", "*.warmup"]
#: warm starts across designs (driver option warm_start): each trajectory component's
#: optimum starts the same component's solve of the designs proposed later
WARM_START = {f"trajectories.{objective}.initial_guess": f"trajectories.{objective}.optimum"
              for objective in ("effectiveness", "efficiency")}


class FlatModelWarning(UserWarning):
    """A design's flat model is implausible (best L/D or trim alpha; see ``sanity``)."""


def _aero(prob, mission, aero, **group):
    """AeroGroup of an AeroSpec; the level-flight trim with the mission's vehicle."""
    vehicle = load_mission(mission).vehicle
    options = dict(coefficient_model=aero.coefficient_model, calibration=aero.calibration,
                   drag_model=aero.drag_model, cd0=aero.cd0,
                   zero_lift_angle=aero.zero_lift_angle,
                   leading_edge_suction=aero.leading_edge_suction,
                   mass=float(vehicle.mass), g=float(vehicle.g), **group)
    if aero.lattice is not None:
        options.update(num_chordwise=aero.lattice[0], num_spanwise=aero.lattice[1])
    return prob.model.add_subsystem("aero", AeroGroup(**options), promotes=["*"])


def _design_variables(model, names=tuple(DESIGN_UNITS)):
    for name in names:
        units = DESIGN_UNITS[name]
        lower, upper = DESIGN_BOUNDS[name]
        model.add_design_var(name, lower=lower, upper=upper, units=units)


def _stability(model):
    model.add_constraint("Cm_alpha", upper=-STABILITY_MARGIN, units="1/rad")
    model.add_constraint("Cn_beta", lower=STABILITY_MARGIN, units="1/rad")


def _trajectories(model, mission, trajectory):
    """Both TrajectoryComps of a TrajectorySpec (a chain when the warm-up is on)."""
    settings = {objective: trajectory.options_for(objective) for objective in OBJECTIVES}
    # with the warm-up the efficiency solve starts from the effectiveness optimum, which
    # arrives by a connection: a chain, not independent solves (a ParallelGroup only then)
    chained = settings["efficiency"].get("warmup") is not None
    par = model.add_subsystem("trajectories", om.Group() if chained else om.ParallelGroup(),
                              promotes_inputs=list(COEFFICIENT_NAMES))
    for objective, options in settings.items():
        par.add_subsystem(objective, TrajectoryComp(
            objective=objective, mission=mission, trajectory_options=options),
            promotes_inputs=list(COEFFICIENT_NAMES))
    if chained:
        par.connect("effectiveness.optimum", "efficiency.warmup")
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


def ledger_metadata(mission=None, trajectory_options=None, **aero):
    """What a resumed co-design ledger must match beyond the driver's own settings.

    The mission's content (hash of :func:`mission_record`), the aircraft model's
    settings (``aero``: :data:`AERO_SETTINGS`' keywords) and the trajectory options
    (:meth:`~uas_codesign_mdao.spec.CodesignSpec.ledger_metadata`): the driver folds it
    into its ledger signature (option ``ledger_metadata``), so ``restart_from`` refuses a
    ledger written for another mission or other model settings.
    """
    spec = CodesignSpec(aero=AeroSpec(**aero),
                        trajectory=TrajectorySpec(options=trajectory_options))
    return spec.ledger_metadata(mission_record(mission)[1])


def _spec_of_keywords(driver_options, warm_start=True, trajectory_options=None, **aero):
    """The specification of ``build_codesign_problem``'s keywords, and the runtime options.

    ``driver_options`` mixes the driver part's settings (``n_initial``, ``seed``, ...),
    other driver options (``corr``, ...) and the runtime ones (``ledger_file``, ...).
    """
    options = dict(driver_options or {})
    runtime = {k: options.pop(k) for k in list(options) if k in RUNTIME_DRIVER_OPTIONS}
    fields = {f.name for f in dataclasses.fields(DriverSpec)} - {"options", "warm_start"}
    driver = {k: options.pop(k) for k in list(options) if k in fields}
    execution = {k: runtime.pop(k) for k in ("workers", "procs_per_model") if k in runtime}
    spec = CodesignSpec(aero=AeroSpec(**aero),
                        trajectory=TrajectorySpec(options=trajectory_options),
                        driver=DriverSpec(**driver, warm_start=warm_start, options=options),
                        execution=ExecutionSpec(**execution))
    return spec, runtime


def build_codesign_problem(spec=None, *, aero=None, mission=None, driver_options=None,
                           recorder=None, **settings):
    """The nested multi-objective co-design problem (paper eq. 1, section IV).

    Parameters
    ----------
    spec : CodesignSpec, optional
        The declared problem (:mod:`uas_codesign_mdao.spec`): aircraft model,
        trajectory options, driver settings and execution. Default
        ``CodesignSpec()``, the paper's budget and settings, which ``uas-codesign run``
        also runs. Instead of it the settings may be given as keywords (below).
    aero : om.System, optional
        Your own aircraft model instead of the package's aero chain (``AeroGroup``):
        any OpenMDAO system (promoted into the model) with the design variables as
        inputs (taper, sweep_le [deg], twist_tip [deg], control_fraction) and as outputs
        the flat-model coefficients the trajectories fly (:data:`AERO_OUTPUTS`: kL, kD
        [kg/m]; k_l, k_m, k_n [kg]; alpha_0 [rad]; kDi [m/kg]; suction [-]; alpha_0 =
        kDi = suction = 0 is the paper's eq. 6a) and the stability derivatives Cm_alpha,
        Cn_beta [1/rad]. The spec's aircraft part (``spec.aero``) is then unused and
        must be the default; the system's class enters the ledger's signature.
    mission : None, path, dict or Mission
        The survey mission (None: the paper's, ``missions/survey.yaml``).
    driver_options : dict, optional
        With ``spec``: the driver options that say where and how to run
        (:data:`~uas_codesign_mdao.spec.RUNTIME_DRIVER_OPTIONS`: ``ledger_file``,
        ``restart_from``, ``callback``, ``verbose``, ``workers``, ...; ``workers`` and
        ``procs_per_model`` over the spec's execution part). Without ``spec`` also any
        driver setting (``n_initial``, ``max_infill``, ``seed``, ``corr``, ...), which
        goes into the specification's driver part. Its ``ledger_metadata`` is added to
        the spec's (:meth:`~uas_codesign_mdao.spec.CodesignSpec.ledger_metadata`).
    recorder : None, str or CaseRecorder
        A SqliteRecorder file name (or a recorder) attached to the driver; it records
        the design variables, objectives, constraints and the scalars in ``RECORDED``.
    **settings
        Without ``spec``: the aircraft model's settings (:data:`AERO_SETTINGS`:
        ``coefficient_model``, ``calibration``, ``drag_model``, ``cd0``,
        ``zero_lift_angle``, ``leading_edge_suction``, ``lattice``; see
        :class:`~uas_codesign_mdao.spec.AeroSpec`), ``trajectory_options`` (for both
        trajectory components) and ``warm_start`` (start each design's trajectory
        optimizations from the optimum of the nearest design evaluated before it was
        proposed, ``WARM_START``; False: every design starts cold, as the paper's runs).

    Returns
    -------
    om.Problem
        Set up, the default design loaded.
    """
    if spec is None:
        spec, runtime = _spec_of_keywords(driver_options, **settings)
    elif not isinstance(spec, CodesignSpec):
        raise TypeError(f"spec must be a CodesignSpec; got {type(spec).__name__} (give a "
                        "mission as mission=...)")
    elif settings:
        raise TypeError(f"settings {sorted(settings)} given beside a spec: they belong in it "
                        "(spec.replace(...))")
    else:
        runtime = dict(driver_options or {})
        unknown = sorted(set(runtime) - set(RUNTIME_DRIVER_OPTIONS))
        if unknown:
            raise TypeError(f"driver_options {unknown} are settings of the problem: give "
                            "them in spec.driver (DriverSpec)")
    if aero is not None:
        if not isinstance(aero, System):
            raise TypeError(f"aero must be an OpenMDAO System (a Group or component); got "
                            f"{type(aero).__name__}")
        if spec.aero != AeroSpec():
            raise TypeError("spec.aero (the package's aircraft model settings) given beside "
                            "aero=: your system is the aircraft model; leave spec.aero at "
                            "its default")
    prob = om.Problem(reports=False)
    if aero is None:
        _aero(prob, mission, spec.aero)
    else:
        prob.model.add_subsystem("aero", aero, promotes=["*"])
    _trajectories(prob.model, mission, spec.trajectory)
    _design_variables(prob.model)
    prob.model.add_objective("J_energy", units="N*s")
    prob.model.add_objective("J_time", units="s")
    _stability(prob.model)
    options = {**spec.driver.driver_options(),
               "procs_per_model": spec.execution.procs_per_model}
    if spec.execution.workers is not None:  # None: the driver's one process
        options["workers"] = spec.execution.workers
    options.update(runtime)
    options["ledger_metadata"] = {**spec.ledger_metadata(mission_record(mission)[1]),
                                  **(runtime.get("ledger_metadata") or {})}
    if aero is not None:
        options["ledger_metadata"]["aero_system"] = (f"{type(aero).__module__}."
                                                     f"{type(aero).__qualname__}")
    if spec.driver.warm_start:
        options.setdefault("warm_start", dict(WARM_START))
    prob.driver = MultiObjectiveBayesianDriver(**options)
    _attach(prob.driver, recorder)
    prob.setup()
    if aero is not None:
        _check_aero_outputs(prob)
    _prune_recorded(prob)
    set_design(prob, NAMED_DESIGNS["default"])
    return prob


def _prune_recorded(prob):
    """Drop the ``RECORDED`` names this model does not have (OpenMDAO warns about them).

    CD0 under the paper's drag model; a user's aero group's own outputs.
    """
    import fnmatch

    options = prob.driver.recording_options
    outputs = prob.model.list_outputs(val=False, prom_name=True, out_stream=None,
                                      all_procs=True)
    names = {n for name, meta in outputs for n in (name, meta["prom_name"])}
    options["includes"] = [p for p in options["includes"]
                           if any(fnmatch.fnmatchcase(n, p) for n in names)]


#: what an aircraft model gives the co-design (promoted outputs; ``aero=`` of
#: :func:`build_codesign_problem`): the flat-model coefficients and the stability
#: derivatives
AERO_OUTPUTS = (*COEFFICIENT_NAMES, "Cm_alpha", "Cn_beta")


def _check_aero_outputs(prob):
    """A user's aero system must give every output the co-design reads (named if not)."""
    outputs = prob.model.list_outputs(val=False, prom_name=True, out_stream=None,
                                      all_procs=True)
    given = {meta["prom_name"] for name, meta in outputs if name.startswith("aero.")}
    missing = [name for name in AERO_OUTPUTS if name not in given]
    if missing:
        raise ValueError(f"aero must output {', '.join(AERO_OUTPUTS)} (promoted); missing: "
                         f"{', '.join(missing)} (alpha_0 = kDi = suction = 0 is the paper's "
                         "eq. 6a: output them as zeros for it)")


def build_sequential_problem(coefficient_model="paper", calibration=None, recorder=None,
                             lattice=None, maxiter=50, drag_model="profile", cd0=None,
                             zero_lift_angle="lattice", mission=None,
                             leading_edge_suction=1.0):
    """The sequential baseline (paper Fig. 1), first step: the airframe alone.

    Maximizes the flat model's lift-to-drag ratio in level flight at the cruise speed
    (``LD_cruise`` of ``FlatPerformanceComp``, 22 m/s, the mission's vehicle mass) over
    the same design variables and bounds, subject to the same stability constraints,
    with SLSQP (analytic / complex-step partials). It is the aircraft the trajectories
    then fly (the same drag model, CD0 and zero-lift angle), so the sequential and the
    nested approach are compared on one aircraft. ``LD_lattice``, the lattice's own
    ``CL / (CD0 + CDi)`` at alpha 6 deg (the same CD0; with ``drag_model='paper'`` the
    build-up's, which that model does not use), is reported beside it. The elevon
    fraction is not a design variable of this step: at zero deflection it changes
    neither L/D nor the stability derivatives, so it stays at the default design's 0.7
    (a static airframe study has no way to size the elevon). The trajectories of the
    resulting design are then optimized with :func:`evaluate_design` (the second step).

    Returns
    -------
    om.Problem
        Set up, starting from the default design.
    """
    prob = om.Problem(reports=False)
    # the design as outputs: what the one-problem baseline (build_sequential) passes on
    design = prob.model.add_subsystem("design", om.IndepVarComp(), promotes=["*"])
    for name, units in DESIGN_UNITS.items():
        design.add_output(name, float(NAMED_DESIGNS["default"][name]), units=units)
    aero = _aero(prob, mission, AeroSpec(
        coefficient_model=coefficient_model, calibration=calibration, drag_model=drag_model,
        cd0=cd0, zero_lift_angle=zero_lift_angle, lattice=lattice,
        leading_edge_suction=leading_edge_suction))
    if drag_model == "profile":
        cd0_name = "CD0"
    else:  # the lattice's L/D still needs a profile drag: the build-up's
        prob.model.add_subsystem("static_drag", ProfileDragComp(
            num_chordwise=aero.options["num_chordwise"],
            num_spanwise=aero.options["num_spanwise"]),
            promotes_inputs=["taper", "sweep_le"], promotes_outputs=[("CD0", "CD0_static")])
        cd0_name = "CD0_static"
    prob.model.add_subsystem("static", om.ExecComp("LD_lattice = CL / (CD0 + CDi)"),
                             promotes_inputs=["CL", "CDi", ("CD0", cd0_name)],
                             promotes_outputs=["LD_lattice"])
    # control_fraction has no effect on L/D or stability (no deflection at cruise)
    _design_variables(prob.model, ("taper", "sweep_le", "twist_tip"))
    prob.model.add_objective("LD_cruise", scaler=-1.0)
    _stability(prob.model)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=maxiter, tol=1e-8,
                                         disp=False)
    _attach(prob.driver, recorder)
    prob.setup(force_alloc_complex=True)
    _prune_recorded(prob)
    set_design(prob, NAMED_DESIGNS["default"])
    return prob


def attach_recorder(driver, recorder):
    """Record the driver's cases (design variables, responses, ``RECORDED``) in ``recorder``.

    A recorder added after ``setup`` starts at the next ``final_setup`` (``run_driver``).
    """
    _attach(driver, recorder)


#: what the sequential baseline's airframe step passes on (build_sequential)
SEQUENTIAL_OUTPUTS = (*DESIGN_UNITS, *COEFFICIENT_NAMES, "Cm_alpha", "Cn_beta", "LD_cruise",
                      "LD_max", "alpha_trim", "LD_lattice", "CD0")


def build_sequential(mission=None, trajectory_options=None, maxiter=50, **aero):
    """The sequential baseline (paper Fig. 1) as one problem: airframe, then trajectories.

    The airframe optimization of :func:`build_sequential_problem` (SLSQP on the flat
    model's L/D at 22 m/s under the stability constraints) runs inside an
    ``om.SubmodelComp`` (``airframe``), which gives the optimized design and its
    coefficients (:data:`SEQUENTIAL_OUTPUTS`) to the two trajectory optimizations of the
    co-design (``trajectories``: the same components, options and mission). One
    ``run_model`` runs both steps; the airframe's SLSQP reports through
    ``prob.model.airframe.problem.driver.result``.

    Parameters
    ----------
    mission : None, path, dict or Mission
    trajectory_options : dict, optional
        Both trajectory components' options (default the co-design's).
    maxiter : int
        SLSQP's iteration limit.
    **aero
        The aircraft model's settings (:data:`AERO_SETTINGS`).

    Returns
    -------
    om.Problem
        Set up; its driver runs the model once.
    """
    step1 = build_sequential_problem(mission=mission, maxiter=maxiter, **aero)
    prob = om.Problem(reports=False)
    prob.model.add_subsystem("airframe", om.SubmodelComp(
        problem=step1, outputs=list(SEQUENTIAL_OUTPUTS)), promotes=["*"])
    _trajectories(prob.model, mission, TrajectorySpec(options=trajectory_options))
    prob.driver.xdsm_label = "sequential design (paper Fig. 1): run once"
    prob.driver.xdsm_returns = "the airframe's optimum and its trajectories"
    prob.setup()
    return prob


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


def analyze_aircraft(design, mission=None, x_cg=None, backend="builtin", twist_law="avl",
                     **aero):
    """Every scalar of the aero chain for one design (the co-design's AeroGroup).

    Parameters
    ----------
    design : mapping
        taper, sweep_le [deg], twist_tip [deg], control_fraction (and optionally x_cg).
    mission : None, path, dict or Mission
        Its vehicle's mass sets the level-flight trim (default: the paper's survey).
    x_cg : float, optional
        Centre of gravity [m] (default 0.13, the CG rule).
    backend : {'builtin', 'avl'}
    twist_law : {'avl', 'linear'}
    **aero
        The aircraft model's settings (:data:`AERO_SETTINGS`).

    Returns
    -------
    dict
        name -> (value, units) for every scalar output: the geometry, the lattice, the
        build-up (CD0, S_wet, Re_wing), the coefficients and the level flight.
    """
    from openmdao.utils.mpi import MPI

    prob = om.Problem(comm=MPI.COMM_SELF if MPI else None, reports=False)
    _aero(prob, mission, AeroSpec(**aero), backend=backend, twist_law=twist_law)
    prob.setup()
    set_design(prob, design)
    if x_cg is not None:
        prob.set_val("x_cg", float(x_cg), units="m")
    prob.run_model()
    out = {}
    for name, meta in prob.model.get_io_metadata(("output",), ["units", "shape"],
                                                 return_rel_names=False).items():
        if meta["shape"] in ((1,), ()) and not name.startswith("_auto_ivc."):
            out[meta["prom_name"]] = (float(prob.get_val(meta["prom_name"])[0]), meta["units"])
    return out


def flight_coefficients(prob):
    """The flight core's coefficients of a problem's aero chain, for ``solve_trajectory``.

    All of :data:`~uas_codesign_mdao.flight.dynamics.COEFFICIENT_NAMES` (kL, kD [kg/m],
    k_l, k_m, k_n [kg], alpha_0 in the core's rad, kDi [m/kg], suction), read from the
    promoted outputs of an ``AeroGroup``: taking only the first five would fly the
    paper's eq. 6a instead (no zero-lift angle, no suction).
    """
    from .aero.coefficients import COEFFICIENT_UNITS

    k = {name: float(prob.get_val(name, units=COEFFICIENT_UNITS[name])[0])
         for name in COEFFICIENT_NAMES}
    k["alpha_0"] = float(np.radians(k["alpha_0"]))
    return k


def sanity(values, alpha_max, name="design"):
    """The flat model's sanity findings for one design's values (one line each).

    ``values`` holds ``LD_max``, ``alpha_LD_max`` and ``alpha_trim`` (deg, as
    :func:`evaluate_design` returns them); ``alpha_max`` the mission's alpha limit
    [rad]. Best L/D outside 4-25, or a trim angle of attack at the cruise speed beyond
    the alpha limit (:func:`~uas_codesign_mdao.flight.performance.sanity_findings`).
    """
    p = FlatPerformance(speed=CRUISE_SPEED, alpha_trim=np.radians(values["alpha_trim"]),
                        LD_cruise=values.get("LD_cruise", np.nan),
                        thrust_cruise=values.get("thrust_cruise", np.nan),
                        LD_max=values["LD_max"], alpha_LD_max=np.radians(values["alpha_LD_max"]),
                        speed_LD_max=values.get("speed_LD_max", np.nan))
    return sanity_findings(p, alpha_max, name)


def design_name(design):
    """A design as one short text: ``taper 0.47, sweep 37.5 deg, twist -4.5 deg, f_C 0.7``."""
    return (f"taper {design['taper']:.4g}, sweep {design['sweep_le']:.4g} deg, twist "
            f"{design['twist_tip']:.4g} deg, f_C {design['control_fraction']:.4g}")


def evaluate_design(design, mission=None, initial_guess=None, spec=None, **settings):
    """Aero chain and both trajectory optimizations of one design.

    ``initial_guess`` maps 'efficiency' and 'effectiveness' to a trajectory
    component's ``optimum`` (e.g. this design's, from a study's ledger) to start from;
    the cold start otherwise. The aircraft model and the trajectory options are a
    :class:`~uas_codesign_mdao.spec.CodesignSpec`'s (its aero and trajectory parts), or
    given as :func:`build_codesign_problem`'s keywords (``settings``: those of
    :data:`AERO_SETTINGS` and ``trajectory_options``).

    A flat model that is not an aircraft's (best L/D outside 4-25, or level flight at
    the cruise speed beyond the mission's alpha limit) is warned about, once per
    design, with a :class:`FlatModelWarning` naming it; the findings are also in the
    result (``'findings'``).

    Returns
    -------
    dict
        The design, J_energy [N s], J_time [s], Cm_alpha, Cn_beta [1/rad], the
        coefficients (alpha_0 in deg), the flat model's level flight (``PERFORMANCE``:
        CD0 (NaN under ``drag_model='paper'``), alpha_trim [deg], LD_cruise,
        thrust_cruise [N], LD_max, alpha_LD_max [deg], speed_LD_max [m/s]), the
        sanity ``findings``, and the two TrajectoryResult objects
        (``'efficiency_result'``, ``'effectiveness_result'``); ``success`` False (with
        ``message``) when a trajectory optimization failed.
    """
    # one process's problem even under mpirun (a report runs on rank 0 alone)
    from openmdao.utils.mpi import MPI

    if spec is None:
        trajectory = TrajectorySpec(options=settings.pop("trajectory_options", None))
        spec = CodesignSpec(aero=AeroSpec(**settings), trajectory=trajectory)
    elif settings:
        raise TypeError(f"settings {sorted(settings)} given beside a spec: they belong in it")
    prob = om.Problem(comm=MPI.COMM_SELF if MPI else None, reports=False)
    _aero(prob, mission, spec.aero)
    par = _trajectories(prob.model, mission, spec.trajectory)
    prob.setup()
    set_design(prob, design)
    for objective, state in (initial_guess or {}).items():
        prob.set_val(f"trajectories.{objective}.initial_guess", state)
    out = dict(design=dict(design), success=True, message="")
    try:
        prob.run_model()
    except om.AnalysisError as exc:
        out.update(success=False, message=str(exc))
    for name in ("Cm_alpha", "Cn_beta", *COEFFICIENT_NAMES, *PERFORMANCE):
        if name == "CD0" and spec.aero.drag_model == "paper":
            out[name] = float("nan")
            continue
        out[name] = float(prob.get_val(name)[0])
    out["findings"] = sanity(out, load_mission(mission).limits.alpha_max, design_name(design))
    for finding in out["findings"]:
        warnings.warn(finding, FlatModelWarning, stacklevel=2)
    if out["success"]:
        out["J_energy"] = float(prob.get_val("J_energy")[0])
        out["J_time"] = float(prob.get_val("J_time")[0])
        for objective in ("efficiency", "effectiveness"):
            out[f"{objective}_result"] = getattr(par, objective).last_result
    else:
        out["J_energy"] = out["J_time"] = np.nan
    return out
