"""uas-codesign-mdao: multi-objective co-design of small unmanned aircraft.

Use the public API through ``import uas_codesign_mdao.api as uas``.
"""

__version__ = "0.1.0"
