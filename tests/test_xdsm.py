"""XDSM diagrams of any problem, against expectations written out by hand."""

import subprocess
import sys

import openmdao.api as om
import pytest
from openmdao.core.driver import Driver

from tests.conftest import available
from uas_codesign_mdao.xdsm import xdsm_of


def t(name):
    return r"\text{" + name.replace("_", r"\_") + "}"


class Inner(om.ExplicitComponent):
    """f = z1 + z2, found (as far as the diagram knows) by an optimization of its own."""

    def setup(self):
        self.add_input("z1")
        self.add_input("z2")
        self.add_output("f")

    def compute(self, inputs, outputs):
        outputs["f"] = inputs["z1"] + inputs["z2"]

    def xdsm_inner_loop(self):
        return {"optimizer": "inner optimizer", "analyses": [("m", "inner model")],
                "connections": [("optimizer", "m", ["w"]), ("m", "optimizer", ["J_w"])],
                "result": ["w*"]}


def _problem(driver):
    prob = om.Problem(reports=False)
    model = prob.model
    model.add_subsystem("a", om.ExecComp("y = 2 * x"), promotes=["*"])
    par = model.add_subsystem("par", om.ParallelGroup(), promotes=["*"])
    par.add_subsystem("b", om.ExecComp("z1 = y ** 2"), promotes=["*"])
    par.add_subsystem("c", om.ExecComp("z2 = y + 1"), promotes=["*"])
    model.add_subsystem("d", Inner(), promotes=["*"])
    model.add_design_var("x", lower=0.0, upper=1.0)
    model.add_objective("f")
    model.add_constraint("z2", upper=3.0)
    prob.driver = driver
    prob.setup()
    return prob


def _systems(x):
    return [(s.node_name, s.style, s.label, s.stack) for s in x.systems]


def _connections(x):
    return {(c.src, c.target): set(c.label) for c in x.connections}


def test_every_block_and_connection_of_a_hand_written_problem():
    x = xdsm_of(_problem(om.ScipyOptimizeDriver(optimizer="SLSQP")))
    assert _systems(x) == [
        ("driver", "Optimization", t("ScipyOptimizeDriver (SLSQP)"), False),
        ("a", "Function", t("a"), False),
        ("par_b", "Function", t("par.b"), True),       # a ParallelGroup: stacked
        ("par_c", "Function", t("par.c"), True),
        ("d", "SubOptimization", t("d"), False),      # a nested optimization: one block
    ]
    assert _connections(x) == {
        ("driver", "a"): {t("x")}, ("a", "par_b"): {t("y")}, ("a", "par_c"): {t("y")},
        ("par_b", "d"): {t("z1")}, ("par_c", "d"): {t("z2")},
        ("par_c", "driver"): {t("z2")}, ("d", "driver"): {t("f")}}
    assert [o.label for o in x.left_outs.values()] == [[t("optimal design")]]


def test_a_nested_optimization_expands_into_its_inner_loop():
    x = xdsm_of(_problem(om.ScipyOptimizeDriver(optimizer="SLSQP")), expand=True)
    names = [s.node_name for s in x.systems]
    assert names == ["driver", "a", "par_b", "par_c", "d_opt", "d_m"]
    styles = {s.node_name: (s.style, s.label) for s in x.systems}
    assert styles["d_opt"] == ("SubOptimization", t("d: inner optimizer"))
    assert styles["d_m"] == ("Function", t("inner model"))
    connections = _connections(x)
    # the component's inputs enter its optimizer; its outputs leave from it
    assert connections[("par_b", "d_opt")] == {t("z1")}
    assert connections[("d_opt", "driver")] == {t("f")}
    assert connections[("d_opt", "d_m")] == {t("w")}
    assert connections[("d_m", "d_opt")] == {t("J_w")}
    assert [o.label for o in x.right_outs.values()] == [[t("w*")]]
    # the process runs the inner loop inside the outer one
    assert x.processes[0].systems == ["driver", "a", "par_b", "par_c", "d_opt", "d_m",
                                      "d_opt", "driver"]


@pytest.mark.parametrize("driver, returns", [
    (lambda: om.DOEDriver(om.UniformGenerator(num_samples=3)), "DOE cases"),
    (lambda: Driver(), "model outputs"),
])
def test_the_driver_block_says_what_the_driver_returns(driver, returns):
    d = driver()
    x = xdsm_of(_problem(d))
    assert x.systems[0].label == t(type(d).__name__)
    assert [o.label for o in x.left_outs.values()] == [[t(returns)]]


def test_the_codesign_draws_the_papers_nested_architecture(tmp_path):
    from uas_codesign_mdao.codesign import build_codesign_problem
    from uas_codesign_mdao.xdsm import codesign_xdsm

    prob = build_codesign_problem(driver_options=dict(ledger_file=str(tmp_path / "l.jsonl")))
    blocks = codesign_xdsm(prob)
    assert blocks.systems[0].label == t("MultiObjectiveBayesianDriver (EHVI x PoF)")
    assert [o.label for o in blocks.left_outs.values()] == [[t("Pareto front")]]
    styles = {s.node_name: s.style for s in blocks.systems}
    assert styles["trajectories_efficiency"] == styles["trajectories_effectiveness"] == \
        "SubOptimization"
    nested = codesign_xdsm(prob, expand=True)
    connections = _connections(nested)
    for objective in ("efficiency", "effectiveness"):
        node = f"trajectories_{objective}"
        labels = {s.node_name: s.label for s in nested.systems}
        assert labels[f"{node}_opt"] == t(f"trajectories.{objective}: trajectory optimizer "
                                          f"({objective}, IPOPT)")
        assert connections[(f"{node}_opt", f"{node}_flat_map")] == {t("x_T")}
        assert connections[(f"{node}_flat_map", f"{node}_flight_model")] == {t("u_T")}
        assert connections[(f"{node}_flight_model", f"{node}_opt")] == {t("g_T"), t("J_T")}
        assert t("kL") in connections[("aero_coefficients", f"{node}_opt")]
    # the efficiency solve starts from the effectiveness optimum: a connection
    assert connections[("trajectories_effectiveness_opt", "trajectories_efficiency_opt")] \
        == {t("optimum")}


SCRIPT = '''
import openmdao.api as om
from openmdao.core.driver import Driver

prob = om.Problem(reports=False)
prob.model.add_subsystem("paraboloid", om.ExecComp("f = (x - 3) ** 2 + x * y"),
                         promotes=["*"])
prob.model.add_design_var("x", lower=-5, upper=5)
prob.model.add_design_var("y", lower=-5, upper=5)
prob.model.add_objective("f")
prob.driver = om.ScipyOptimizeDriver(optimizer="COBYLA")
prob.setup()
prob.run_driver()
raise SystemExit("the script ran past its set-up")
'''


def test_openmdao_uas_xdsm_draws_a_users_script(tmp_path):
    """OpenMDAO's command line with the plugin command: the script stops after set-up."""
    script = tmp_path / "my_model.py"
    script.write_text(SCRIPT)
    openmdao = [sys.executable, "-c", "import sys; from openmdao.utils.om import openmdao_cmd;"
                " sys.argv[0] = 'openmdao'; sys.exit(openmdao_cmd())"]
    res = subprocess.run([*openmdao, "uas_xdsm", str(script), "-o", str(tmp_path / "out"),
                          "--no-pdf"], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "out" / "my_model.tex").exists()
    tex = (tmp_path / "out" / "my_model.tikz").read_text()
    assert "ScipyOptimizeDriver (COBYLA)" in tex and "paraboloid" in tex
    assert "ran past its set-up" not in res.stderr + res.stdout
    if available("pdflatex"):  # skipped part, failed under UAS_CODESIGN_REQUIRE_ALL=1
        res = subprocess.run([*openmdao, "uas_xdsm", str(script), "-o",
                              str(tmp_path / "pdf")], capture_output=True, text=True,
                             cwd=tmp_path)
        assert (tmp_path / "pdf" / "my_model.pdf").stat().st_size > 1000, res.stdout


def test_a_submodel_with_its_own_optimizer_is_a_nested_optimization():
    """om.SubmodelComp whose problem has a driver: one block, or expanded into that
    driver and its components (the sequential baseline's airframe step)."""
    inner = om.Problem(reports=False)
    inner.model.add_subsystem("design", om.IndepVarComp("w", 1.0), promotes=["*"])
    inner.model.add_subsystem("m", om.ExecComp("J = (w - 2) ** 2 + p"), promotes=["*"])
    inner.model.add_design_var("w", lower=0.0, upper=5.0)
    inner.model.add_objective("J")
    inner.driver = om.ScipyOptimizeDriver(optimizer="SLSQP")
    outer = om.Problem(reports=False)
    outer.model.add_subsystem("sub", om.SubmodelComp(problem=inner, inputs=["p"],
                                                     outputs=["w", "J"]), promotes=["*"])
    outer.model.add_subsystem("after", om.ExecComp("y = 3 * w"), promotes=["*"])
    outer.setup()
    blocks = xdsm_of(outer)
    assert [(s.node_name, s.style) for s in blocks.systems] == [
        ("driver", "Optimization"), ("sub", "SubOptimization"), ("after", "Function")]
    assert _connections(blocks)[("sub", "after")] == {t("w")}
    nested = xdsm_of(outer, expand=True)
    assert [(s.node_name, s.style, s.label) for s in nested.systems] == [
        ("driver", "Optimization", t("Driver")),
        ("sub_opt", "SubOptimization", t("sub: ScipyOptimizeDriver (SLSQP)")),
        ("sub_m", "Function", t("m")),  # the IndepVarComp is the inner driver's variable
        ("after", "Function", t("after"))]
    connections = _connections(nested)
    assert connections[("sub_opt", "sub_m")] == {t("w")}      # the inner design variable
    assert connections[("sub_m", "sub_opt")] == {t("J")}      # the inner objective
    assert connections[("sub_opt", "after")] == {t("w")}
