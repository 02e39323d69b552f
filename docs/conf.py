"""Sphinx configuration of the documentation site (``pip install ".[docs]"``).

Build: ``python -m sphinx -b html -W --keep-going docs docs/_build/html`` (what CI
runs). Pages generated at build time into ``docs/generated/``: the MOBO driver's
options table (from its declarations) and the benchmark records (from the JSON files
the benchmarks write, ``benchmarks/results/``), and the tables and figures the pages
quote from those records (``docs/records.py``: the ``bench`` role).
"""

import json
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs"))

import records  # noqa: E402  (the bench role and the tables rendered from the records)

project = "uas-codesign-mdao"
author = "uas-codesign-mdao maintainers"
copyright = "2026, " + author
release = "0.1.0"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
]
source_suffix = {".rst": "restructuredtext", ".md": "markdown"}
root_doc = "index"
exclude_patterns = ["_build", "generated", "records.py"]
myst_heading_anchors = 3
autosummary_generate = True
# each object on the page of the module that defines it (a package's page lists its
# modules; the names it re-exports are documented where they are defined)
autodoc_default_options = {"members": True, "undoc-members": False,
                           "ignore-module-all": True}
autosummary_ignore_module_all = True
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
html_theme = "alabaster"
# every public object has a docstring (constants are documented by their #: comments)
numpydoc_validation_checks = {"GL08"}
numpydoc_validation_exclude = {r"\.[A-Z][A-Z0-9_]*$"}


GENERATED = pathlib.Path(__file__).parent / "generated"


def _cell(value):
    """A table cell: numbers to 4 significant digits, the rest as short text."""
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (dict, list)):
        text = json.dumps(value)
        return text if len(text) <= 60 else text[:57] + "..."
    return str(value).replace("|", "/").replace("\n", " ")


def _benchmarks_page():
    """Every benchmarks/results/*.json: its provenance, settings and rows as tables."""
    lines = ["# Benchmark records", "",
             "Rendered at build time from the JSON files the benchmarks write "
             "(`benchmarks/results/`); each says which commit, date and machine produced "
             "it and with which settings. Run the benchmark to refresh its record.", ""]
    for path in sorted((ROOT / "benchmarks" / "results").glob("*.json")):
        record = json.loads(path.read_text())
        lines += [f"## {path.stem}", ""]
        provenance = {k: record[k] for k in ("benchmark", "commit", "date") if k in record}
        provenance.update(record.get("provenance") or {})
        for key, value in provenance.items():
            lines.append(f"- {key}: `{_cell(value)}`")
        for key in ("machine", "settings"):
            if isinstance(record.get(key), dict):
                lines.append(f"- {key}: " + ", ".join(f"{k} = `{_cell(v)}`"
                                                      for k, v in record[key].items()))
        rows = [r for r in record.get("rows") or [] if isinstance(r, dict)]
        if rows:
            columns = [c for c in rows[0] if not isinstance(rows[0][c], (dict, list))][:12]
            lines += ["", "| " + " | ".join(columns) + " |",
                      "|" + " --- |" * len(columns)]
            lines += ["| " + " | ".join(_cell(r.get(c)) for c in columns) + " |"
                      for r in rows]
        lines.append("")
    return "\n".join(lines)


def _write_generated(app):
    from uas_codesign_mdao.drivers import MultiObjectiveBayesianDriver

    GENERATED.mkdir(exist_ok=True)
    table = MultiObjectiveBayesianDriver().options.to_table(fmt="github")
    (GENERATED / "driver_options.md").write_text(table + "\n")
    (GENERATED / "benchmarks.md").write_text(_benchmarks_page())
    records.write_tables(GENERATED)


def setup(app):
    """Sphinx hook: the generated pages are written before the build reads the sources."""
    app.connect("builder-inited", _write_generated)
    app.add_role("bench", records.bench_role)
