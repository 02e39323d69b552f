"""A co-design study on disk: run, resume and report (what ``uas-codesign run`` does).

The output folder holds everything a report or a resume reads; nothing outside it is
read again (editing the mission file after the run changes neither):

* ``settings.json``: the study's settings, its
  :class:`~uas_codesign_mdao.spec.CodesignSpec` but the execution part (``"spec"``, as
  :meth:`~uas_codesign_mdao.spec.CodesignSpec.to_dict` writes it; a resume reuses it);
* ``mission.yaml``: the mission as given (its YAML text; the packaged survey's when
  none was given);
* ``mission.json``: that mission as the code read it (every default filled in, SI
  units, angles in rad) and the SHA-256 of its canonical form;
* ``versions.json``: the Python and package versions that started the study;
* ``study.lock``: locked by the process working on the folder (released when it ends,
  or is killed), so a second process cannot run, resume or report it at the same time;
* ``ledger.jsonl`` and ``ledger.checkpoint.json``: the driver's evaluation ledger (its
  signature holds the mission's hash and the model settings: a resume against another
  mission is refused);
* ``cases.sql`` (``cases_resume<N>.sql`` for resumed parts): OpenMDAO case databases
  (under MPI with several colours, OpenMDAO's parallel files ``cases.sql_<rank>`` and
  ``cases.sql_meta``);
* ``driver.json``: the driver's results (fronts, hypervolume history, timing, the
  surrogates' leave-one-out accuracy);
* ``summary.json``, ``table1.md`` and the PNG figures, rebuilt by :func:`report`.

Every setting, the mission and the output folder are checked before the folder is
made, so a run that is refused leaves nothing behind. Under ``mpirun`` every process
runs the same call; rank 0 alone checks and writes the folder, and the others get its
result (or its error).
"""

from ..codesign import FlatModelWarning
from .case_files import LOCK_WAIT, drop_unstarted_case_files
from .folder import (
    DESIGN_NAMES,
    FORMAT,
    OBJECTIVES,
    PACKAGES,
    READS,
    StudyError,
    StudyWarning,
    check_output_folder,
    package_versions,
    study_spec,
)
from .progress import ProgressBar
from .report import choose_designs, report, table1
from .runner import resume, run

__all__ = ["DESIGN_NAMES", "FORMAT", "LOCK_WAIT", "OBJECTIVES", "PACKAGES", "READS",
           "FlatModelWarning", "ProgressBar", "StudyError", "StudyWarning",
           "check_output_folder", "choose_designs", "drop_unstarted_case_files",
           "package_versions", "report", "resume", "run", "study_spec", "table1"]
