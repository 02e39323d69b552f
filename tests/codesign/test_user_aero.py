"""The co-design with the user's own aircraft model (build_codesign_problem(aero=...))."""

import pathlib
import re

import numpy as np
import openmdao.api as om
import pytest

from uas_codesign_mdao.codesign import AERO_OUTPUTS, build_codesign_problem
from uas_codesign_mdao.spec import AeroSpec, CodesignSpec, DriverSpec

DOCS = pathlib.Path(__file__).parents[2] / "docs" / "codesign.md"


def _docs_block():
    section = DOCS.read_text().split("### Your own aircraft model", 1)[1].split("\n## ", 1)[0]
    return re.search(r"```python\n(.*?)```", section, re.S)[1]


def test_the_docs_example_flies_the_users_coefficients(tmp_path, monkeypatch, capsys):
    """docs/codesign.md's block runs as written: the trajectories receive exactly the
    user's coefficients (connected, not defaulted) and the driver records every design."""
    monkeypatch.chdir(tmp_path)
    namespace = {}
    exec(compile(_docs_block(), "docs/codesign.md (own aircraft)", "exec"), namespace)
    prob = namespace["prob"]
    out = capsys.readouterr().out.strip()
    assert out.startswith("7 designs;") and out.endswith("on the front")
    assert len(prob.driver.evaluations) == 7
    # the last design evaluated: the trajectory inputs are the user's outputs
    for name in AERO_OUTPUTS[:8]:
        for objective in ("efficiency", "effectiveness"):
            assert prob.get_val(f"trajectories.{objective}.{name}")[0] == \
                prob.get_val(f"aero.{name}")[0], (objective, name)
    kL = 0.518 * (1.0 + 0.2 * (prob.get_val("taper")[0] - 0.47)
                  - 0.004 * (prob.get_val("sweep_le", units="deg")[0] - 37.5))
    assert prob.get_val("kL")[0] == pytest.approx(kL, rel=1e-12)
    # successful designs have real trajectories: J_time of a 13.99 s survey is near it
    done = [e for e in prob.driver.evaluations if e["success"]]
    assert done and all(12.0 < e["F"][1] < 20.0 for e in done)
    signature = (tmp_path / "my_aircraft" / "ledger.jsonl").read_text().splitlines()[0]
    assert "metadata.aero_system" in signature and "MyAircraft" in signature


def test_a_missing_output_is_named_and_a_built_in_setting_beside_it_refused():
    class Partial(om.ExplicitComponent):
        def setup(self):
            for name in ("taper", "sweep_le", "twist_tip", "control_fraction"):
                self.add_input(name, 0.5)
            for name in ("kL", "kD", "k_l", "k_m", "k_n", "Cm_alpha", "Cn_beta"):
                self.add_output(name, 1.0)

    small = CodesignSpec(driver=DriverSpec(n_initial=6, max_infill=1, n_validate=0))
    with pytest.raises(ValueError, match=r"aero must output .*; missing: alpha_0, kDi, "
                                         r"suction \(alpha_0 = kDi = suction = 0"):
        build_codesign_problem(small, aero=Partial())
    with pytest.raises(TypeError, match="spec.aero .* given beside aero="):
        build_codesign_problem(small.replace(aero=AeroSpec(cd0=0.02)), aero=Partial())
    with pytest.raises(TypeError, match="aero must be an OpenMDAO System"):
        build_codesign_problem(small, aero=np.zeros(3))
