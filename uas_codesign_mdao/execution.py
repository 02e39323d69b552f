"""How a study uses this machine: its cores and the fixed proposal batch.

Light on purpose (standard library only): the command line's help reads these values.
"""

import os

#: designs proposed per infill iteration (Kriging believer beyond the first): fixed,
#: so that a study's designs never depend on the machine's core count (workers)
BATCH_SIZE = 2


def usable_cores():
    """Cores this process may run on (its affinity mask), the default ``workers``."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # no affinity masks (macOS)
        return os.cpu_count() or 1
