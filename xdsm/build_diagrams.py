"""Build the XDSM diagrams of both architectures from the live models.

The sequential approach (paper Fig. 1) and the nested multi-objective co-design, as
``.tex`` (pyXDSM) and, when ``pdflatex`` exists, PDF; the same as ``uas-codesign xdsm``.

Run: ``python3 xdsm/build_diagrams.py [OUT]`` (default: this folder's ``build/``).
"""

import pathlib
import sys

from uas_codesign_mdao.xdsm import write_diagrams

if __name__ == "__main__":
    here = pathlib.Path(__file__).parent
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else here / "build"
    for path in write_diagrams(out):
        print(path)
