"""Every ```python block of docs/*.md runs as written, or says which test runs it.

A block preceded by ``<!-- example: run by tests/FILE.py -->`` is executed by that test
(which must read it from this page); ``<!-- example: not run by the tests: WHY -->``
says why not. Every other block runs here, in a fresh namespace, in a temporary folder.
"""

import pathlib
import re

import pytest

DOCS = pathlib.Path(__file__).parents[1] / "docs"
ROOT = DOCS.parent
BLOCK = re.compile(r"(?:<!-- example: (?P<note>.*?) -->\s*\n)?^```python[ \t]*\n(?P<code>.*?)"
                   r"^```[ \t]*$", re.M | re.S)


def _blocks():
    for page in sorted(DOCS.glob("*.md")):
        for n, match in enumerate(BLOCK.finditer(page.read_text()), 1):
            yield pytest.param(page, match["note"], match["code"], id=f"{page.stem}-{n}")


BLOCKS = list(_blocks())


def test_the_docs_have_examples():
    assert len(BLOCKS) >= 8


@pytest.mark.parametrize("page, note, code", BLOCKS)
def test_a_docs_example_runs_or_names_its_test(page, note, code, tmp_path, monkeypatch):
    if note is not None:
        run_by = re.fullmatch(r"run by (tests/\S+\.py)", note)
        if run_by:
            test = (ROOT / run_by[1]).read_text()
            assert page.name in test, f"{run_by[1]} does not read {page.name}"
            return
        assert re.fullmatch(r"not run by the tests: .{20,}", note), note
        return
    monkeypatch.chdir(tmp_path)
    exec(compile(code, f"{page.name} (python block)", "exec"), {"__name__": "__docs__"})
