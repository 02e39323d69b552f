"""B-spline basis: structure, derivatives, symbolic evaluation, bad input."""

import casadi as ca
import numpy as np
import pytest

from uas_codesign_mdao.flight import BSplineBasis


def test_paper_basis_has_13_functions_and_partitions_unity():
    b = BSplineBasis()
    assert b.num_basis == 13
    assert b.degree == 6
    np.testing.assert_allclose(b.breakpoints, np.linspace(0, 5, 8))
    tau = np.linspace(0, 5, 301)
    np.testing.assert_allclose(b.matrix(tau).sum(axis=1), 1.0, atol=1e-14)
    # clamped: the end values are the end coefficients
    np.testing.assert_allclose(b.matrix([0.0, 5.0])[[0, 1], [0, 12]], 1.0)
    # degree 5 on 9 breakpoints also gives 13 (the other reading, docs/departures.md section 14)
    assert BSplineBasis(5, 9).num_basis == 13


@pytest.mark.parametrize("order", [1, 2, 3, 4])
def test_derivatives_match_finite_differences(order):
    b = BSplineBasis()
    rng = np.random.default_rng(0)
    c = rng.normal(size=(13, 2))
    tau = np.linspace(0.2, 4.8, 23)
    h = 1e-4
    fd = (b.matrix(tau + h, order - 1) - b.matrix(tau - h, order - 1)) @ c / (2 * h)
    np.testing.assert_allclose(b.matrix(tau, order) @ c, fd, rtol=1e-6, atol=1e-6 * 10 ** order)


def test_symbolic_evaluation_equals_numeric_everywhere():
    b = BSplineBasis()
    c = np.random.default_rng(1).normal(size=(13, 3))
    t = ca.SX.sym("t")
    for order in range(5):
        f = ca.Function("f", [t], [b.symbolic(t, c, order)])
        for x in [0.0, 0.31, 5 / 7, 2.5, 4.999, 5.0]:
            np.testing.assert_allclose(np.array(f(x)).ravel(), (b.matrix([x], order) @ c)[0],
                                       rtol=1e-12, atol=1e-10)


@pytest.mark.parametrize("degree, num_breakpoints", [(4, 2), (6, 8), (6, 20), (8, 12)])
def test_the_polynomial_form_gives_de_boors_values_at_any_time(degree, num_breakpoints):
    b = BSplineBasis(degree, num_breakpoints)
    rng = np.random.default_rng(3)
    # inside the intervals, on every breakpoint (the right interval's), both ends
    tau = np.concatenate([rng.uniform(0.0, 5.0, 200), b.breakpoints, [1e-13, 5.0 - 1e-13]])
    fast = b.polynomial_matrices(tau, degree)
    assert len(fast) == degree + 1
    for d, matrix in enumerate(fast):
        exact = b.matrix(tau, d)
        np.testing.assert_allclose(matrix, exact, rtol=0,
                                   atol=1e-13 * max(1.0, np.max(np.abs(exact))))
    one = b.polynomial_matrices(2.5, 2)  # a scalar time, as the integrator asks
    assert [m.shape for m in one] == [(1, b.num_basis)] * 3
    with pytest.raises(ValueError, match=r"tau must lie in \[0, 5.0\]"):
        b.polynomial_matrices([-0.1])
    with pytest.raises(ValueError, match=rf"max_derivative must lie in \[0, {degree}\]"):
        b.polynomial_matrices([1.0], degree + 1)


def test_fit_reproduces_a_spline_exactly():
    b = BSplineBasis()
    c = np.random.default_rng(2).normal(size=(13, 4))
    tau = np.linspace(0, 5, 200)
    np.testing.assert_allclose(b.fit(tau, b.matrix(tau) @ c), c, atol=1e-10)


@pytest.mark.parametrize("kwargs, message", [
    (dict(degree=3), "degree must be an integer >= 4"),
    (dict(num_breakpoints=1), "num_breakpoints must be an integer >= 2"),
    (dict(tau_end=0.0), "tau_end must be a finite positive number"),
])
def test_bad_basis_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        BSplineBasis(**kwargs)


def test_out_of_range_times_are_rejected():
    with pytest.raises(ValueError, match=r"tau must lie in \[0, 5.0\]"):
        BSplineBasis().matrix([5.5])
