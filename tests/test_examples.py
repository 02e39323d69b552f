"""Examples run top to bottom (small budgets) and print what they promise."""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]


def test_aero_chain_example():
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "aero_chain.py"), "--quick",
                          "--avl"], capture_output=True, text=True, check=True).stdout
    match = re.search(r"stable in pitch from ([\d.]+) deg of sweep, in yaw from ([\d.]+)", out)
    pitch, yaw = float(match.group(1)), float(match.group(2))
    # docs/modelling.md section 3: stable in pitch from ~28-29 deg, in yaw from a few degrees
    assert 25.0 < pitch < 32.0
    assert 0.0 < yaw < 10.0
    assert "AVL" in out


def test_survey_trajectory_example():
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "survey_trajectory.py")],
                         capture_output=True, text=True, check=True).stdout
    assert out.count("success=True") == 2
    errors = [float(x) for x in re.findall(r"position error ([\d.e+-]+) m", out)]
    assert len(errors) == 2 and max(errors) < 1e-3
    # the default aircraft, every coefficient of it (five would fly the paper's eq. 6a:
    # 13.75 s, not 14.00 s)
    times = [float(x) for x in re.findall(r"flight time ([\d.]+) s", out)]
    assert abs(times[0] - 14.00) < 0.01 and "suction=1" in out


def test_paper_reproduction_example_small_budget(tmp_path):
    out = subprocess.run([sys.executable, str(ROOT / "examples" / "paper_reproduction.py"),
                          "--initial", "6", "--infill", "1", "--validate", "1", "--models",
                          "paper", "--lattice", "6", "16", "--no-figures",
                          "--out", str(tmp_path)],
                         capture_output=True, text=True, check=True).stdout
    assert "[paper] 8 designs" in out
    assert re.search(r"\[paper\] front: best J1 [\d.]+ N s", out)
    assert "| default | 0.470 | 37.50 | -4.50 | 0.700 |" in out
    assert re.search(r"\[paper\] sequential \(max L/D\) design taper", out)
    assert not list(tmp_path.rglob("*.png"))  # --no-figures
