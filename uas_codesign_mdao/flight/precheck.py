"""Mission suite and feasibility pre-check.

Pure numpy; nothing here imports OpenMDAO.

:func:`suite_missions` lists the mission suite (``missions/suite/*.yaml`` and the
packaged survey), missions of different character for benchmarks and tests.
"""

import importlib.resources
import pathlib

__all__ = ["SUITE_SURVEY", "suite_missions"]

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
