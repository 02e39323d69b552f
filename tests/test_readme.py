"""README.md: its Python examples run as written, it stays short, and no link is dead.

Every ```python block of README.md is executed, in order, each in a fresh namespace in
a temporary directory (the blocks write their ledgers and case files into the current
directory). Every relative link and image in README.md and docs/*.md must name a file
of the repository; http(s) links and #anchors are not checked.
"""

import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
MAX_LINES = 200

FENCE = re.compile(r"^```.*?^```[ \t]*$", re.M | re.S)
PYTHON_BLOCK = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.M | re.S)
CODE_SPAN = re.compile(r"`[^`\n]*`")
LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")


def python_blocks():
    return PYTHON_BLOCK.findall(README.read_text(encoding="utf-8"))


def _block_id(index, code):
    first = next((ln for ln in code.splitlines() if ln.strip() and not ln.startswith(
        ("import ", "from "))), "")
    words = re.sub(r"[^A-Za-z0-9_]+", " ", first).split()[:3]
    return f"{index}-" + "-".join(words)


BLOCKS = python_blocks()


def test_readme_has_python_examples():
    assert len(BLOCKS) >= 4, "README's API at a glance: aero, trajectory, MOBO, co-design"


@pytest.mark.parametrize("code", BLOCKS, ids=[_block_id(i, c) for i, c in enumerate(BLOCKS)])
def test_readme_python_block_runs(code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    namespace = {"__name__": "__readme__"}
    exec(compile(code, f"{README.name} (python block)", "exec"), namespace)
    if "solve_trajectory" in code:  # the numbers its comments state
        res = namespace["res"]
        assert res.success
        assert res.flight_time == pytest.approx(14.0, abs=0.05)
        assert res.J_energy == pytest.approx(45.1, abs=0.05)
        assert res.simulate()["position_error"] < 1e-3
    if "build_codesign_problem" in code:  # a front of flown designs
        front = namespace["prob"].driver.pareto["F"]
        assert set(front) == {"J_energy", "J_time"}
        assert len(front["J_energy"]) >= 1 and min(front["J_time"]) > 10.0
    if "MultiObjectiveBayesianDriver" in code:  # the hypervolume never falls
        hv = namespace["driver"].hv_history
        assert len(hv) >= 2 and all(b >= a - 1e-12 for a, b in zip(hv, hv[1:]))


def test_readme_is_at_most_200_lines():
    lines = README.read_text(encoding="utf-8").splitlines()
    assert len(lines) <= MAX_LINES, f"README.md has {len(lines)} lines (at most {MAX_LINES})"


def _links(path):
    """Relative link and image targets of a Markdown file (outside code), anchors cut."""
    text = FENCE.sub("", path.read_text(encoding="utf-8"))
    text = CODE_SPAN.sub("", text)
    for target in LINK.findall(text):
        if re.match(r"[a-zA-Z][a-zA-Z0-9+.-]*:", target) or target.startswith("#"):
            continue  # http(s), mailto: ...; an anchor in the same page
        yield target.split("#", 1)[0]


MARKDOWN = [README] + sorted((ROOT / "docs").glob("*.md"))


@pytest.mark.parametrize("path", MARKDOWN, ids=[str(p.relative_to(ROOT)) for p in MARKDOWN])
def test_relative_links_point_to_files_of_the_repository(path):
    dead, outside = [], []
    for target in _links(path):
        resolved = (path.parent / target).resolve()
        if not resolved.is_relative_to(ROOT):
            outside.append(target)
        elif not resolved.exists():
            dead.append(target)
    assert not outside, f"{path.name} links outside the repository: {outside}"
    assert not dead, f"{path.name} links to missing files: {dead}"


def test_link_check_sees_links():
    """The link pattern finds README's links and images (a pattern that finds nothing
    would pass the check above vacuously)."""
    targets = list(_links(README))
    assert "docs/xdsm_codesign.png" in targets
    assert "docs/index.md" in targets


def test_citation_and_license_match_the_package():
    import yaml

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    setup = (ROOT / "setup.py").read_text(encoding="utf-8")
    assert f'version="{cff["version"]}"' in setup
    assert cff["license"] == "Apache-2.0" and 'license="Apache-2.0"' in setup
    assert "Apache License\n" in (ROOT / "LICENSE").read_text() and \
        "Version 2.0, January 2004" in (ROOT / "LICENSE").read_text()
    paper = cff["preferred-citation"]
    bibtex = README.read_text(encoding="utf-8").split("```bibtex", 1)[1].split("```", 1)[0]
    assert paper["title"] in bibtex
    for author in paper["authors"]:
        assert f"{author['family-names']}, {author['given-names']}" in bibtex
    # the driver's citation (OpenMDAO's `cite` attribute) names the same paper
    from uas_codesign_mdao.drivers.mobo_driver import MultiObjectiveBayesianDriver

    assert paper["title"] in " ".join(MultiObjectiveBayesianDriver().cite.split())
