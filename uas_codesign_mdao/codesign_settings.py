"""The co-design's trajectory settings: where they differ from the flight core's defaults.

Light on purpose (no OpenMDAO, no CasADi): the command line's help shows these defaults.
"""

from .flight.settings import TrajectorySettings

#: the co-design's own defaults: a normal solve takes 30-85 iterations (0.3-3 s); a start
#: that wanders is cut at 200 and the fallback starts take over. An iteration cap, not a
#: wall-time one, keeps runs deterministic on any machine; the time cap is only a safety
#: net
CODESIGN_TRAJECTORY = {"max_iter": 200, "max_time": 60.0}


def trajectory_settings(objective, trajectory_options=None):
    """The co-design's TrajectoryOptimizer options for one objective.

    ``trajectory_options`` (the user's) win over the co-design's own defaults. The
    efficiency solve starts from the effectiveness optimum (``warmup``): measured on the
    co-design DoE, 68-85 iterations on every design, against 42-500 (and failures) from
    the guess.

    Returns
    -------
    dict
        Options of :class:`~uas_codesign_mdao.flight.TrajectorySettings`.
    """
    options = dict(trajectory_options or {})
    for name, value in CODESIGN_TRAJECTORY.items():
        options.setdefault(name, value)
    if objective == "efficiency":
        options.setdefault("warmup", "effectiveness")
    return options


def codesign_defaults():
    """Every trajectory setting's value in the co-design, where no option changes it."""
    return TrajectorySettings.of(**CODESIGN_TRAJECTORY).as_dict()
