"""The OpenMDAO reproducers of docs/openmdao_behaviours.md run as written (each asserts
the behaviour it shows), and the opt-in restore removes both behaviours."""

import pathlib
import re
import subprocess
import sys

DOC = pathlib.Path(__file__).parents[1] / "docs" / "openmdao_behaviours.md"
BLOCKS = re.findall(r"```python\n(.*?)```", DOC.read_text(), flags=re.S)

#: each block run as written, then inside the restore, where its closing assertion (the
#: behaviour) must fail; one interpreter for all four runs
SCRIPT = '''
import sys
from uas_codesign_mdao.api import restoring_failed_steps
blocks = {blocks!r}
for i, block in enumerate(blocks):
    exec(compile(block, f"block {{i}}", "exec"), {{}})
    print(f"block {{i}}: the behaviour shows")
    try:
        with restoring_failed_steps():
            exec(compile(block, f"block {{i}} restored", "exec"), {{}})
    except AssertionError:
        print(f"block {{i}}: the restore removes it")
'''


def test_both_reproducers_show_openmdao_behaviour_and_the_restore_removes_it():
    assert len(BLOCKS) == 2
    out = subprocess.run([sys.executable, "-c", SCRIPT.format(blocks=BLOCKS)],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr[-2000:]
    for i in range(2):
        assert f"block {i}: the behaviour shows" in out.stdout
        assert f"block {i}: the restore removes it" in out.stdout
