"""Property-based tests (hypothesis) of the numerical kernels: hypervolume, box
decomposition and EHVI, the B-spline basis, and the flat map."""

import casadi as ca
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from uas_codesign_mdao.drivers.acquisition import ehvi
from uas_codesign_mdao.drivers.pareto import box_decomposition, hypervolume, non_dominated
from uas_codesign_mdao.flight.bspline import BSplineBasis
from uas_codesign_mdao.flight.dynamics import Vehicle, rotation, state_derivative
from uas_codesign_mdao.flight.flatness import evaluate

SETTINGS = settings(max_examples=60, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])
coord = st.floats(0.0, 1.0, allow_nan=False, width=64)


def fronts(m, max_points=8):
    return st.integers(1, max_points).flatmap(
        lambda n: arrays(float, (n, m), elements=coord))


def _hv_2d(F, ref):
    """Independent 2-D hypervolume: the staircase under the points sorted by the first
    objective (a running minimum of the second; no non-dominated filter needed)."""
    F = F[np.all(F < ref, axis=1)]
    F = F[np.lexsort((F[:, 1], F[:, 0]))]
    hv, best = 0.0, ref[1]
    for (a, b), a_next in zip(F, np.append(F[1:, 0], ref[0])):
        best = min(best, b)
        hv += (a_next - a) * (ref[1] - best)
    return hv


def _hv_3d(F, ref):
    """Independent 3-D hypervolume: slabs between the sorted third objectives, each the
    2-D hypervolume of the points below it."""
    F = F[np.all(F < ref, axis=1)]
    z = np.unique(F[:, 2])
    edges = np.append(z, ref[2])
    return sum((edges[k + 1] - edges[k]) * _hv_2d(F[F[:, 2] <= z[k], :2], ref[:2])
               for k in range(len(z)))


REF2, REF3 = np.array([1.1, 1.1]), np.array([1.1, 1.1, 1.1])


@SETTINGS
@given(fronts(2))
def test_hypervolume_2d_equals_the_sweep(F):
    assert hypervolume(F, REF2) == pytest.approx(_hv_2d(F, REF2), rel=1e-12, abs=1e-15)


@SETTINGS
@given(fronts(3))
def test_hypervolume_3d_equals_the_slab_sweep(F):
    assert hypervolume(F, REF3) == pytest.approx(_hv_3d(F, REF3), rel=1e-12, abs=1e-15)


@SETTINGS
@given(fronts(3), arrays(float, (3,), elements=coord),
       st.floats(0.1, 10.0), arrays(float, (3,), elements=st.floats(-5, 5)))
def test_hypervolume_monotone_and_scale_translation_covariant(F, extra, scale, shift):
    hv = hypervolume(F, REF3)
    assert 0.0 <= hv <= np.prod(REF3) + 1e-12
    assert hypervolume(np.vstack([F, extra]), REF3) >= hv - 1e-12  # more points, never less
    assert hypervolume(F[::-1], REF3) == pytest.approx(hv, rel=1e-12, abs=1e-15)
    assert hypervolume(F * scale + shift, REF3 * scale + shift) == pytest.approx(
        hv * scale ** 3, rel=1e-9, abs=1e-12)
    if len(F):  # dominated points change nothing
        assert hypervolume(np.vstack([F, F.max(axis=0) + 1e-3]), REF3) == pytest.approx(
            hv, rel=1e-12, abs=1e-15)


@SETTINGS
@given(st.sampled_from([2, 3]).flatmap(lambda m: fronts(m, 6)))
def test_boxes_tile_exactly_what_the_front_leaves(F):
    m = F.shape[1]
    ref = np.full(m, 1.1)
    floor = np.full(m, -0.5)
    lower, upper = box_decomposition(F[non_dominated(F)], ref)
    assert np.all(upper >= np.maximum(lower, floor) - 1e-15)
    volume = np.prod(upper - np.maximum(lower, floor), axis=1).sum()
    shifted = hypervolume(F - floor, ref - floor)
    assert volume == pytest.approx(np.prod(ref - floor) - shifted, rel=1e-10, abs=1e-12)
    # no box contains a front point's dominated region: a front point is on no box interior
    inside = np.all((F[:, None, :] > lower[None] + 1e-12) & (F[:, None, :] < upper[None]
                                                             - 1e-12), axis=2)
    assert not inside.any()


@SETTINGS
@given(fronts(2, 6), arrays(float, (2,), elements=st.floats(-0.2, 1.2)))
def test_ehvi_tends_to_the_improvement_of_the_mean_as_sigma_vanishes(F, mu):
    lower, upper = box_decomposition(F[non_dominated(F)], REF2)
    improvement = hypervolume(np.vstack([F, mu]), REF2) - hypervolume(F, REF2)
    value = ehvi(mu[None], np.full((1, 2), 1e-9), lower, upper)[0]
    assert value == pytest.approx(improvement, rel=1e-6, abs=1e-9)


@SETTINGS
@given(st.sampled_from([2, 3]).flatmap(lambda m: st.tuples(
    fronts(m, 5), arrays(float, (m,), elements=st.floats(0.0, 1.0)),
    arrays(float, (m,), elements=st.floats(0.05, 0.4)))), st.integers(0, 2 ** 31))
def test_ehvi_equals_monte_carlo(case, seed):
    F, mu, sigma = case
    m = F.shape[1]
    ref = np.full(m, 1.1)
    lower, upper = box_decomposition(F[non_dominated(F)], ref)
    # the improvement of a sample y: the part of [y, ref] the front leaves (the boxes
    # tile that region, a property tested above)
    samples = np.random.default_rng(seed).normal(mu, sigma, (100_000, m))
    gains = np.prod(np.maximum(upper[None] - np.maximum(lower[None], samples[:, None]), 0.0),
                    axis=2).sum(axis=1)
    value = ehvi(mu[None], sigma[None], lower, upper)[0]
    assert value >= 0.0
    assert abs(value - gains.mean()) <= 5 * gains.std() / np.sqrt(len(gains)) + 1e-6


basis_args = st.tuples(st.integers(4, 8), st.integers(2, 10), st.floats(0.5, 20.0))


@SETTINGS
@given(basis_args, arrays(float, (7,), elements=st.floats(0.0, 1.0)))
def test_bspline_partition_of_unity_and_nonnegative(args, fractions):
    degree, breaks, tau_end = args
    b = BSplineBasis(degree, breaks, tau_end)
    tau = fractions * tau_end
    B = b.matrix(tau)
    assert B.shape == (7, b.num_basis)
    assert np.all(B >= -1e-12)
    np.testing.assert_allclose(B.sum(axis=1), 1.0, atol=1e-12)
    for d in range(1, degree + 1):  # the derivative of a constant vanishes
        np.testing.assert_allclose(b.matrix(tau, d).sum(axis=1), 0.0,
                                   atol=1e-8 * (breaks / tau_end) ** d * 10 ** d)


@SETTINGS
@given(basis_args, st.floats(0.05, 0.95), st.integers(0, 2 ** 31))
def test_bspline_derivatives_match_differences_and_the_symbolic_form(args, frac, seed):
    degree, breaks, tau_end = args
    b = BSplineBasis(degree, breaks, tau_end)
    C = np.random.default_rng(seed).normal(size=(b.num_basis, 2))
    tau = frac * tau_end
    h = 1e-6 * tau_end
    for d in range(3):
        fd = (b.matrix([tau + h], d) - b.matrix([tau - h], d)) @ C / (2 * h)
        exact = b.matrix([tau], d + 1) @ C
        scale = 1.0 + np.abs(exact).max() + np.abs(b.matrix([tau], d) @ C).max() / h * 1e-9
        np.testing.assert_allclose(fd, exact, rtol=1e-5, atol=1e-5 * scale)
    t = ca.SX.sym("t")
    for d in range(degree + 1):
        f = ca.Function("f", [t], [b.symbolic(t, C, d)])
        np.testing.assert_allclose(np.array(f(tau)).ravel(), (b.matrix([tau], d) @ C)[0],
                                   rtol=1e-9, atol=1e-9 * (breaks / tau_end) ** d * 10 ** d)


K = {"kL": 0.518, "kD": 0.0253, "k_l": 0.126, "k_m": 0.0855, "k_n": 0.0061}
KV = [K[n] for n in ("kL", "kD", "k_l", "k_m", "k_n")]


@SETTINGS
@given(st.floats(-np.pi, np.pi), st.floats(-1.0, 1.0), st.floats(-0.3, 0.3),
       st.floats(15.0, 30.0), st.floats(-2.0, 2.0), st.floats(0.5, 3.0),
       st.floats(200.0, 900.0), st.floats(-np.pi, np.pi))
def test_flat_map_inverts_the_dynamics_and_is_yaw_invariant(psi, phi, theta, u, v, w, omega,
                                                          turn):
    veh = Vehicle()
    vb = np.array([u, v, -w])  # positive angle of attack: the upright branch
    R = np.array(rotation(psi, phi, theta))
    x = np.zeros(12)
    x[3:6] = psi, phi, theta
    x[6:9] = R @ vb
    dx = state_derivative(x, [omega, 0.0, 0.0], K)
    jet = np.zeros((1, 15))
    jet[0, 0:3], jet[0, 3:6], jet[0, 12] = x[6:9], dx[6:9], psi
    out = evaluate(jet, 1.0, KV)
    assert out["phi"][0] == pytest.approx(phi, abs=1e-9)
    assert out["theta"][0] == pytest.approx(theta, abs=1e-9)
    assert out["thrust"][0] == pytest.approx(veh.kT * omega ** 2, rel=1e-9)
    assert out["alpha"][0] == pytest.approx(np.arctan2(w, u), abs=1e-10)
    # the same flight turned about the vertical: attitude, thrust and angles unchanged
    Rz = np.array([[np.cos(turn), -np.sin(turn), 0], [np.sin(turn), np.cos(turn), 0],
                   [0, 0, 1]])
    turned = jet.copy()
    for k in range(4):
        turned[0, 3 * k:3 * k + 3] = Rz @ jet[0, 3 * k:3 * k + 3]
    turned[0, 12] = psi + turn
    out2 = evaluate(turned, 1.0, KV)
    for name in ("phi", "theta", "thrust", "alpha", "beta", "speed", "wx", "wy", "wz",
                 "delta1", "delta2"):
        assert out2[name][0] == pytest.approx(out[name][0], rel=1e-9, abs=1e-9), name
