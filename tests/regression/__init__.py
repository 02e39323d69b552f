"""Regression values (optima measured by this package; provenance in ``values.json``)."""

import json
import pathlib

VALUES = pathlib.Path(__file__).with_name("values.json")


def regression(key):
    """The regression value ``key`` of ``values.json`` (see ``make_values.py``)."""
    return json.loads(VALUES.read_text())["values"][key]
