"""Forward model and flat map: algebra, trim, flyability of a fixture trajectory."""

import numpy as np
import pytest

from uas_codesign_mdao.flight import (
    BSplineBasis,
    Vehicle,
    casadi_dynamics,
    simulate,
    state_derivative,
)
from uas_codesign_mdao.flight.flatness import FLAT_OUTPUTS, evaluate

# a zero-lift angle of +0.88 deg (the default design's washout) exercises the lift
# about the zero-lift line everywhere below
K = dict(kL=0.5178, kD=0.00191, k_l=0.1257, k_m=0.0855, k_n=0.00613, alpha_0=0.0154,
         kDi=0.528, suction=0.0)
KV = [K[n] for n in ("kL", "kD", "k_l", "k_m", "k_n", "alpha_0", "kDi", "suction")]
#: leading-edge suction: eq. 6a's tilt, the lattice's polar, and half of each
SUCTIONS = (0.0, 1.0, 0.5)


@pytest.mark.parametrize("suction", SUCTIONS)
def test_numpy_and_casadi_models_agree(suction):
    f = casadi_dynamics()
    k = dict(K, suction=suction)
    rng = np.random.default_rng(3)
    for _ in range(5):
        x = rng.normal(size=12)
        x[6] += 20.0
        u = [rng.uniform(300, 900), rng.normal(0, 0.1), rng.normal(0, 0.1)]
        np.testing.assert_allclose(np.array(f(x, u, 0.02, list(k.values()))).ravel(),
                                   state_derivative(x, u, k, r_z=0.02),
                                   rtol=1e-13, atol=1e-12)


def test_the_lattice_polar_is_the_drag_along_the_velocity():
    """Full suction: drag kD V^2 + kDi N^2 / V^2 at any attitude and sideslip; none: eq.
    6a's axial force; half: the mean of the two (the blend of the induced-drag factors)."""
    from uas_codesign_mdao.flight.dynamics import rotation
    rng = np.random.default_rng(8)
    veh = Vehicle()
    for _ in range(10):
        x = np.zeros(12)
        x[3:6] = rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3)
        R = np.array(rotation(*x[3:6]))
        vb = np.array([rng.uniform(15, 30), rng.normal(0, 1), -rng.uniform(-1, 3)])
        x[6:9] = R @ vb
        dx = state_derivative(x, [0.0, 0.0, 0.0], dict(K, suction=1.0))
        aero = R.T @ (veh.mass * (dx[6:9] + [0.0, 0.0, veh.g]))   # body force, no thrust
        V = np.linalg.norm(vb)
        normal = -K["kL"] * V * (vb[2] + np.tan(K["alpha_0"]) * vb[0])
        assert aero[2] == pytest.approx(normal, rel=1e-12) and abs(aero[1]) < 1e-12
        drag = -aero @ vb / V
        assert drag == pytest.approx(K["kD"] * V ** 2 + K["kDi"] * normal ** 2 / V ** 2,
                                     rel=1e-12)
        # eq. 6a's tilt: the same normal force, the drag includes its tilt
        dx = state_derivative(x, [0.0, 0.0, 0.0], K)
        tilt = R.T @ (veh.mass * (dx[6:9] + [0.0, 0.0, veh.g]))
        assert tilt[0] == pytest.approx(-K["kD"] * V * vb[0], rel=1e-12)
        assert tilt[2] == pytest.approx(normal, rel=1e-12)
        dx = state_derivative(x, [0.0, 0.0, 0.0], dict(K, suction=0.5))
        half = R.T @ (veh.mass * (dx[6:9] + [0.0, 0.0, veh.g]))
        assert half[0] == pytest.approx(0.5 * (tilt[0] + aero[0]), rel=1e-12)


def test_level_trim_is_an_equilibrium():
    veh = Vehicle()
    # level flight along x at speed V with nose-down pitch theta = -alpha (FLU, ZXY)
    V = 22.0
    # trim from the flat map of a straight level line
    jet = np.zeros((1, 15))
    jet[0, 0] = V  # tau_end / T_f = 1: tau derivatives are time derivatives
    out = evaluate(jet, 1.0, KV)
    x = np.zeros(12)
    x[3:6] = out["psi"][0], out["phi"][0], out["theta"][0]
    x[6] = V
    u = [out["omega"][0], out["delta1"][0], out["delta2"][0]]
    dx = state_derivative(x, u, K)
    np.testing.assert_allclose(dx[6:], 0.0, atol=1e-10)
    assert out["phi"][0] == pytest.approx(0.0, abs=1e-14)
    # vertical balance by hand: the normal force about the zero-lift line, and the
    # thrust's and drag's vertical parts
    a = out["alpha"][0]
    normal = K["kL"] * V ** 2 * (np.sin(a) - np.cos(a) * np.tan(K["alpha_0"]))
    up = (normal * np.cos(a) + out["thrust"][0] * np.sin(a)
          - K["kD"] * V ** 2 * np.cos(a) * np.sin(a))
    assert 0 < a < np.radians(15)
    assert up == pytest.approx(veh.mass * veh.g, rel=1e-12)
    # level trim in closed form: kL V^2 (tan(alpha) - tan(alpha_0)) = m g
    assert np.tan(a) == pytest.approx(np.tan(K["alpha_0"]) + veh.mass * veh.g
                                      / (K["kL"] * V ** 2), rel=1e-12)


def test_no_lift_at_the_zero_lift_angle():
    # at alpha = alpha_0 the wing carries nothing: the body-z force vanishes
    V, a0 = 20.0, K["alpha_0"]
    x = np.zeros(12)
    x[5] = -a0  # pitch nose up by alpha_0 along a level velocity: alpha = alpha_0
    x[6] = V
    dx = state_derivative(x, [0.0, 0.0, 0.0], K)
    from uas_codesign_mdao.flight.dynamics import rotation
    R = np.array(rotation(*x[3:6]))
    fb = R.T @ (Vehicle().mass * (dx[6:9] + [0.0, 0.0, Vehicle().g]))
    assert fb[2] == pytest.approx(0.0, abs=1e-12)
    assert fb[0] == pytest.approx(-K["kD"] * V * V * np.cos(a0), rel=1e-12)


def test_five_coefficients_mean_the_papers_eq_6a():
    from uas_codesign_mdao.flight import coefficient_vector

    five = {n: K[n] for n in ("kL", "kD", "k_l", "k_m", "k_n")}
    np.testing.assert_array_equal(coefficient_vector(five), KV[:5] + [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(coefficient_vector(KV[:5]), KV[:5] + [0.0, 0.0, 0.0])
    np.testing.assert_array_equal(coefficient_vector(KV[:6]), KV[:6] + [0.0, 0.0])
    np.testing.assert_array_equal(coefficient_vector(KV[:7]), KV[:7] + [0.0])
    with pytest.raises(ValueError, match=r"kDi \(induced-drag factor\) must be >= 0"):
        coefficient_vector(dict(K, kDi=-1.0))
    with pytest.raises(ValueError, match=r"suction \(leading-edge suction\) must lie in "
                                         r"\[0, 1\]; got 1.5"):
        coefficient_vector(dict(K, suction=1.5))
    with pytest.raises(ValueError, match=r"kDi .* must be positive with a leading-edge "
                                         r"suction above 0 \(suction 1\)"):
        coefficient_vector(dict(K, kDi=0.0, suction=1.0))
    with pytest.raises(ValueError, match=r"alpha_0 .* must lie in \[-20, 20\] deg; got 30"):
        coefficient_vector(dict(K, alpha_0=np.radians(30.0)))


@pytest.mark.parametrize("suction", SUCTIONS)
def test_flat_map_inverts_the_force_equations_at_random_states(suction):
    veh = Vehicle()
    rng = np.random.default_rng(4)
    from uas_codesign_mdao.flight.dynamics import rotation
    for _ in range(20):
        psi, phi, theta = rng.uniform(-np.pi, np.pi), rng.uniform(-1, 1), rng.uniform(-0.3, 0.3)
        R = np.array(rotation(psi, phi, theta))
        # positive angle of attack: lift up, the flat map's upright branch
        vb = np.array([rng.uniform(15, 30), rng.normal(0, 1), -rng.uniform(0.5, 3)])
        x = np.zeros(12)
        x[3:6] = psi, phi, theta
        x[6:9] = R @ vb
        omega = rng.uniform(200, 900)
        k = dict(K, suction=suction)
        dx = state_derivative(x, [omega, 0.0, 0.0], k)
        jet = np.zeros((1, 15))
        jet[0, 0:3] = x[6:9]
        jet[0, 3:6] = dx[6:9]
        jet[0, 12] = psi
        out = evaluate(jet, 1.0, list(k.values()))
        assert out["phi"][0] == pytest.approx(phi, abs=1e-10)
        assert out["theta"][0] == pytest.approx(theta, abs=1e-10)
        assert out["thrust"][0] == pytest.approx(veh.kT * omega ** 2, rel=1e-10)
        assert out["omega"][0] == pytest.approx(omega, rel=1e-10)
        assert out["alpha"][0] == pytest.approx(np.arctan2(-vb[2], vb[0]), abs=1e-12)
        assert out["beta"][0] == pytest.approx(np.arcsin(vb[1] / np.linalg.norm(vb)), abs=1e-12)


@pytest.fixture(scope="module")
def s_turn():
    """A climbing S-turn at 22 m/s, fitted onto the paper's basis (15 s)."""
    b = BSplineBasis()
    Tf = 15.0
    tau = np.linspace(0, 5, 400)
    t = tau * Tf / 5
    px, py = 22 * t, 20 * np.sin(2 * np.pi * t / Tf)
    pz = 5 + 3 * np.sin(np.pi * t / Tf)
    psi = np.arctan2(20 * 2 * np.pi / Tf * np.cos(2 * np.pi * t / Tf), 22.0)
    return b, b.fit(tau, np.column_stack([px, py, pz, psi])), Tf


def _flat(b, C, Tf, tau):
    P = [b.matrix(tau, d) @ C for d in range(5)]
    jet = np.column_stack([P[1][:, :3], P[2][:, :3], P[3][:, :3], P[4][:, :3], P[0][:, 3],
                           P[1][:, 3], P[2][:, 3]])
    return P, evaluate(jet, 5 / Tf, KV)


def _state(b, C, Tf, t):
    tau = np.clip(np.atleast_1d(t) * 5 / Tf, 0, 5)
    P, o = _flat(b, C, Tf, tau)
    return (np.column_stack([P[0][:, :3], o["psi"], o["phi"], o["theta"], P[1][:, :3] * 5 / Tf,
                             o["wx"], o["wy"], o["wz"]]),
            np.column_stack([o["omega"], o["delta1"], o["delta2"]]), o["yaw_torque"])


def test_fixture_trajectory_is_flyable_only_with_the_yaw_torque(s_turn):
    b, C, Tf = s_turn
    te = np.linspace(0, Tf, 61)
    ref = _state(b, C, Tf, te)[0].T
    x0 = ref[:, 0]

    def u(t):
        return _state(b, C, Tf, t)[1][0]

    def rz(t):
        return _state(b, C, Tf, t)[2][0]

    sol = simulate(x0, u, (0, Tf), K, r_z_of_t=rz, t_eval=te, rtol=1e-10, atol=1e-10)
    assert sol.success
    assert np.max(np.linalg.norm(sol.y[:3] - ref[:3], axis=0)) < 1e-3
    assert np.degrees(np.max(np.abs(sol.y[3:6] - ref[3:6]))) < 1e-3
    # negative test: without r_z the same inputs do not fly this trajectory
    sol = simulate(x0, u, (0, Tf), K, t_eval=te, rtol=1e-10, atol=1e-10)
    assert np.max(np.linalg.norm(sol.y[:3] - ref[:3], axis=0)) > 1.0


def test_flat_outputs_are_finite_and_named(s_turn):
    b, C, Tf = s_turn
    _, o = _flat(b, C, Tf, np.linspace(0, 5, 11))
    assert set(o) == set(FLAT_OUTPUTS)
    assert all(np.all(np.isfinite(v)) for v in o.values())


@pytest.mark.parametrize("kwargs, message", [
    (dict(mass=0.0), r"vehicle.mass must be a finite positive number"),
    (dict(Ixx=float("nan")), r"vehicle.Ixx must be a finite positive number"),
])
def test_bad_vehicle(kwargs, message):
    with pytest.raises(ValueError, match=message):
        Vehicle(**kwargs)


def test_bad_coefficients_are_named():
    with pytest.raises(ValueError, match=r"coefficient kL must be positive"):
        state_derivative(np.ones(12), [1, 0, 0], dict(K, kL=-1.0))
    with pytest.raises(ValueError, match=r"coefficients are missing \['k_n'\]"):
        state_derivative(np.ones(12), [1, 0, 0], {k: v for k, v in K.items() if k != "k_n"})


@pytest.mark.requires("c_compiler")
def test_compiled_flat_map_equals_the_interpreted_one(tmp_path):
    import os
    import subprocess
    import sys

    from uas_codesign_mdao.flight.flatness import flat_map, numeric_flat_map

    compiled, symbolic = numeric_flat_map(), flat_map()
    rng = np.random.default_rng(5)
    jet = rng.normal(size=(15, 50))
    jet[0] += 20.0
    np.testing.assert_allclose(np.array(compiled.map(50)(jet, 0.4, KV)),
                               np.array(symbolic.map(50)(jet, 0.4, KV)), rtol=1e-12, atol=1e-12)
    # a compiler is on CI and on the development machines: the copy must be compiled
    assert compiled.class_name() != symbolic.class_name()
    # without a compiler (or when disabled) the interpreted map is used
    code = ("from uas_codesign_mdao.flight.flatness import numeric_flat_map as f; "
            "print(f().class_name())")
    env = dict(os.environ, UAS_CODESIGN_NO_COMPILE="1", XDG_CACHE_HOME=str(tmp_path))
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, check=True).stdout.strip()
    assert out == symbolic.class_name()
