"""The OpenMDAO reproducers of docs/openmdao_behaviours.md run as written (each asserts
the behaviour it shows), and the opt-in restore removes both behaviours."""

import pathlib
import re
import subprocess
import sys

import pytest

DOC = pathlib.Path(__file__).parents[1] / "docs" / "openmdao_behaviours.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)


def test_the_page_has_both_reproducers():
    assert len(BLOCKS) == 2


@pytest.mark.parametrize("index", [0, 1])
def test_a_reproducer_shows_openmdao_behaviour(index):
    out = subprocess.run([sys.executable, "-c", BLOCKS[index]], capture_output=True,
                         text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]


@pytest.mark.parametrize("index", [0, 1])
def test_the_restore_removes_the_behaviour(index):
    # the same script inside the restore: its closing assertion (the behaviour) fails
    code = ("from uas_codesign_mdao.api import restoring_failed_steps\n"
            "with restoring_failed_steps():\n"
            + "".join(f"    {line}\n" for line in BLOCKS[index].splitlines()))
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=300)
    assert out.returncode != 0 and "AssertionError" in out.stderr, out.stderr[-2000:]
