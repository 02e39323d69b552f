"""``python -m uas_codesign_mdao.cli``: the ``uas-codesign`` command."""

import sys

from . import main

sys.exit(main())
