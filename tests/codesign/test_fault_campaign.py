"""Fault campaign of issue 6 on the real co-design: trajectory non-convergence injected at
random designs, and a study killed with SIGKILL at 10 random moments, each followed by
``uas-codesign resume``."""

import json
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import openmdao.api as om

from uas_codesign_mdao import study
from uas_codesign_mdao.drivers.ledger import read_ledger

# small but real: coarse lattice, the paper's trajectory problem; ~1-2 s per design
SMALL = dict(n_initial=6, max_infill=5, n_validate=1, seed=7, lattice=(6, 16), progress=False,
             figures=False)
START = ("import sys; from uas_codesign_mdao import study; "
         "study.run(sys.argv[1], n_initial=6, max_infill=5, n_validate=1, seed=7, "
         "lattice=(6, 16), progress=False, figures=False)")
N = 6 + 5 + 1


def _evaluations(folder):
    return json.loads((pathlib.Path(folder) / "driver.json").read_text())["evaluations"]


def _processes_naming(folder):
    """Processes whose command line names ``folder`` (a killed run's orphans)."""
    out = subprocess.run(["ps", "-eo", "pid=,args="], capture_output=True, text=True,
                         check=True).stdout
    return [line for line in out.splitlines() if str(folder) in line]


def _kill_after(cmd, seconds):
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        proc.wait(timeout=seconds)
        assert proc.returncode == 0, proc.stderr.read().decode()[-2000:]
        return False  # finished before the kill
    except subprocess.TimeoutExpired:
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        return True


def test_sigkill_at_ten_random_moments_then_resume_gives_the_uninterrupted_front(tmp_path):
    reference = study.run(tmp_path / "reference", **SMALL)
    ref_evals = _evaluations(tmp_path / "reference")
    folder = tmp_path / "killed"
    rng = np.random.default_rng(2026)
    # seconds after each process starts (start-up and replay take ~5 s of them)
    moments = rng.uniform(4.0, 8.0, 10)
    cli = [sys.executable, "-m", "uas_codesign_mdao.cli"]
    killed = [_kill_after([sys.executable, "-c", START, str(folder)], moments[0])]
    for t in moments[1:]:
        if not (folder / "settings.json").exists():  # killed before the study existed
            killed.append(_kill_after([sys.executable, "-c", START, str(folder)], t))
        else:
            killed.append(_kill_after(cli + ["resume", str(folder), "--quiet", "--no-figures"],
                                      t))
    assert sum(killed) >= 6  # the campaign really interrupted the run (10 here)
    # the killed runs' forked workers (two per run) exit on their own, within about a
    # second of their parent's death (PARENT_CHECK_INTERVAL)
    deadline = time.monotonic() + 10.0
    while _processes_naming(folder) and time.monotonic() < deadline:
        time.sleep(0.5)
    assert not _processes_naming(folder)
    if not (folder / "settings.json").exists():
        subprocess.run([sys.executable, "-c", START, str(folder)], check=True)
    final = subprocess.run(cli + ["resume", str(folder), "--quiet", "--no-figures"],
                           capture_output=True, text=True)
    assert final.returncode == 0, final.stderr[-2000:]
    evals = _evaluations(folder)
    # the same designs, objectives and front as the uninterrupted run
    assert len(evals) == len(ref_evals) == N
    for a, b in zip(evals, ref_evals):
        np.testing.assert_array_equal(a["x"], b["x"])
        assert a["success"] == b["success"]
        np.testing.assert_array_equal(np.array(a["F"], float), np.array(b["F"], float))
    summary = json.loads((folder / "summary.json").read_text())
    assert [p["index"] for p in summary["pareto"]] == [p["index"] for p in reference["pareto"]]
    # nothing lost or repeated: each evaluation finished exactly once in the ledger
    # (read_ledger refuses an evaluation finished twice)
    ledger = read_ledger(folder / "ledger.jsonl")
    assert sorted(ledger.done) == list(range(N)) and not ledger.in_flight
    # every case file is readable; together they hold every finished evaluation
    indices = set()
    # (a file of a process killed while its recorder was being set up holds no case and
    # is removed by the next resume)
    for path in sorted(folder.glob("cases*.sql")):
        reader = om.CaseReader(str(path))
        for name in reader.list_cases("driver", out_stream=None):
            case = reader.get_case(name)
            x = np.array([case.get_val("taper")[0], case.get_val("sweep_le", units="deg")[0],
                          case.get_val("twist_tip", units="deg")[0],
                          case.get_val("control_fraction")[0]])
            indices.add(min(range(N), key=lambda i: np.abs(np.array(evals[i]["x"]) - x).max()))
    assert indices == set(range(N))


def test_injected_non_convergence_is_recorded_and_the_run_goes_on(tmp_path, monkeypatch):
    """Random designs get an IPOPT iteration cap of 2 (a genuine non-converged solve)."""
    from uas_codesign_mdao import codesign
    from uas_codesign_mdao.components import TrajectoryComp
    from uas_codesign_mdao.flight.trajectory import get_optimizer

    class FaultyTrajectoryComp(TrajectoryComp):
        def compute(self, inputs, outputs, discrete_inputs=None, discrete_outputs=None):
            k = np.array([inputs[n][0] for n in ("kL", "kD", "k_l", "k_m", "k_n")])
            # a fixed pseudo-random third of the designs (seeded by the design itself)
            draw = np.random.default_rng(np.round(k * 1e9).astype(np.int64)).random()
            if draw < 1 / 3:
                options = dict(self.options["trajectory_options"] or {})
                options.update(max_iter=2, fallback=False)
                faulty = get_optimizer(self.options["mission"], self.options["objective"],
                                       **options)
                # the component's optimizer solves this design as the faulty one does
                self.optimizer.solve = faulty.solve
                try:
                    return super().compute(inputs, outputs, discrete_inputs,
                                           discrete_outputs)
                finally:
                    del self.optimizer.solve
            return super().compute(inputs, outputs, discrete_inputs, discrete_outputs)

    monkeypatch.setattr(codesign, "TrajectoryComp", FaultyTrajectoryComp)
    summary = study.run(tmp_path / "faulty", **{**SMALL, "max_infill": 4})
    evals = _evaluations(tmp_path / "faulty")
    failed = [e for e in evals if not e["success"]]
    assert len(evals) == 6 + 4 + 1
    assert 1 <= len(failed) < len(evals)
    # injected failures, and the model's own (k_l = 0 at control_fraction 0)
    assert any("did not converge" in e["msg"] for e in failed)
    assert all("did not converge" in e["msg"] or "must be positive" in e["msg"]
               for e in failed), [e["msg"] for e in failed]
    assert summary["n_failed"] == len(failed)
    assert all(e["F"] == [None, None] for e in failed)
    pareto = {p["index"] for p in summary["pareto"]}
    assert pareto and not pareto & {e["index"] for e in failed}
