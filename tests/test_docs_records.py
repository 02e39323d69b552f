"""The documentation's measured numbers come from the benchmark records, and all resolve.

docs/records.py reads ``benchmarks/results/*.json``: the ``bench`` role quotes one figure,
the generated tables render whole records. Here: every role and every generated table a
page uses resolves against the committed records (the Sphinx build, with warnings as
errors, fails on the same; this finds it in the suite), the lookup's grammar, and
README's main results (GitHub shows README as it is, so a test compares it with what the
records say).
"""

import json
import pathlib
import re
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "docs"))

import records  # noqa: E402

ROLE = re.compile(r"\{bench\}`([^`]+)`")
INCLUDE = re.compile(r"```\{include\} generated/([\w-]+)\.md")
PAGES = sorted((ROOT / "docs").glob("*.md"))
#: generated pages conf.py writes itself, not from a record
OWN = {"driver_options", "benchmarks"}


def _roles():
    return [(page.name, spec) for page in PAGES for spec in ROLE.findall(page.read_text())]


def test_the_pages_quote_records():
    assert len(_roles()) >= 40


@pytest.mark.parametrize("page,spec", _roles(), ids=[f"{p}:{s}" for p, s in _roles()])
def test_every_quoted_figure_resolves(page, spec):
    value = records.lookup(spec)
    assert value and value not in ("nan", "None")


def test_every_generated_table_has_its_record():
    records.register_mobo_tables()
    used = {name for page in PAGES for name in INCLUDE.findall(page.read_text())} - OWN
    assert used, "the pages include generated tables"
    missing = sorted(name for name in used if name not in records.TABLES)
    assert not missing, f"no renderer for {missing}"
    for name in used:
        names, render = records.TABLES[name]
        names = (names,) if isinstance(names, str) else names
        text = render(*[records.record(n) for n in names])
        assert text.count("\n|") >= 2 and ("Measured" in text or "Recorded" in text), name


def test_lookup_selects_indexes_formats_and_fails_loudly(tmp_path, monkeypatch):
    monkeypatch.setattr(records, "RESULTS", tmp_path)
    (tmp_path / "demo.json").write_text(json.dumps({"rows": [
        {"problem": "osy", "driver": {"median": 0.94151, "seeds": [0.9, 0.95]}},
        {"problem": "bnh", "driver": {"median": 0.99}},
        {"problem": "bnh", "case": "ridge 1.5 m (201 points)", "driver": {"median": 0.5}}],
        "label": "a=b"}))
    assert records.lookup("demo:rows[problem=osy].driver.median|.3f") == "0.942"
    assert records.lookup("demo:rows[problem=osy].driver.seeds[1]") == "0.95"
    assert records.lookup("demo:rows[1].problem") == "bnh"
    assert records.lookup("demo:rows|len") == "3"
    assert records.lookup("demo:rows[0].driver.median|.1%") == "94.2%"
    with pytest.raises(KeyError, match="no 'mean'"):
        records.lookup("demo:rows[problem=osy].driver.mean")
    assert records.lookup("demo:rows[problem=bnh,case=ridge 1.5 m (201 points)]"
                          ".driver.median") == "0.5"
    with pytest.raises(KeyError, match="2 rows with problem=bnh"):
        records.lookup("demo:rows[problem=bnh].driver.median")
    with pytest.raises(KeyError, match="0 rows with problem=zdt1"):
        records.lookup("demo:rows[problem=zdt1].driver.median")
    with pytest.raises(KeyError, match="no benchmark record nope.json"):
        records.lookup("nope:rows")


def test_readme_main_results_are_the_records():
    readme = (ROOT / "README.md").read_text()
    expected = records.readme_results()
    assert expected in readme, "README's main results differ from the records:\n" + expected
