"""One MPI in a run: the launcher the MPI tests use starts ranks of the very library
mpi4py loads (a pip wheel's or the system's, never one launching the other's)."""

import json
import re
import subprocess
import sys

import pytest

from ..conftest import mpi_launcher, mpi_stack
from .test_mpi import ENV

pytestmark = pytest.mark.requires("mpi")

RANK = ("import json; from mpi4py import MPI; c = MPI.COMM_WORLD; "
        "v = MPI.Get_library_version().strip(' \\n\\x00').splitlines()[0]; "
        "print(json.dumps([c.rank, c.size, v]))")


def test_the_launcher_starts_ranks_of_the_library_mpi4py_loads():
    info = mpi_stack()
    if sys.platform == "linux":
        # the probe read the mapped file: exactly one MPI library in the process
        assert len(info["libmpi"]) == 1, info
    proc = subprocess.run([mpi_launcher(), "-n", "2", sys.executable, "-c", RANK], env=ENV,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    # the ranks' lines can arrive joined (measured: Open MPI 4.1 forwarded both on one
    # line), so take every JSON array wherever it is
    ranks = sorted(json.loads(a) for a in re.findall(r"\[[^\[\]]*\]", proc.stdout))
    # a launcher of another MPI starts two singletons (rank 0 of 1 each), not one world
    assert [r[:2] for r in ranks] == [[0, 2], [1, 2]], proc.stdout
    assert {r[2] for r in ranks} == {info["mpi"]}
