"""The vehicle's mass properties: the paper's by default, checked by an independent model.

The forward model here is written from the paper's eqs. 5-6 (as corrected in
docs/modelling.md) without the package's dynamics: the attitude is integrated as a
rotation matrix (R' = R [omega]x), not as ZXY Euler angles, and the mass properties
are the paper's section IV.B numbers typed in again.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from uas_codesign_mdao.flight import get_optimizer
from uas_codesign_mdao.flight.dynamics import PAPER_INERTIA, Vehicle, plate_inertia
from uas_codesign_mdao.flight.mission import MissionError, load_mission, mission_from_dict

#: paper section IV.B
MASS, IXX, IYY, IZZ = 2.50, 8.35e-3, 1.18e-2, 1.99e-2
AERO = dict(kL=0.5178, kD=0.02527, k_l=0.1257, k_m=0.0855, k_n=0.00613)


def _hat(w):
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _independent_simulation(res, k, inertia, mass=MASS, kT=2.5e-5, g=9.81, n=201):
    """Integrate eqs. 5-6 with the result's inputs from its initial state."""
    t = np.linspace(0.0, res.flight_time, n)
    start = res.sample([0.0])
    psi, phi, theta = start["attitude"][0]
    R0 = Rotation.from_euler("ZXY", [psi, phi, theta]).as_matrix()  # Rz Rx Ry
    inertia = np.asarray(inertia)

    def inputs(s):
        smp = res.sample([min(max(s, 0.0), res.flight_time)])
        return smp["omega"][0], smp["delta1"][0], smp["delta2"][0], smp["yaw_torque"][0]

    def rhs(_, y):
        v, R, w = y[3:6], y[6:15].reshape(3, 3), y[15:18]
        omega, d1, d2, r_z = inputs(_)
        vb = R.T @ v
        speed = np.linalg.norm(v)
        fb = np.array([kT * omega ** 2 - k["kD"] * speed * vb[0], 0.0,
                       -k["kL"] * speed * vb[2]])
        acc = R @ fb / mass - np.array([0.0, 0.0, g])
        q = speed * vb[0]
        tau = np.array([k["k_l"] * q * (d1 - d2), k["k_m"] * q * (d1 + d2),
                        k["k_n"] * q * (d1 - d2) + r_z])
        dw = (tau - np.cross(w, inertia * w)) / inertia
        return np.concatenate([v, acc, (R @ _hat(w)).ravel(), dw])

    y0 = np.concatenate([start["position"][0], start["velocity"][0], R0.ravel(),
                         start["body_rates"][0]])
    sol = solve_ivp(rhs, (0.0, res.flight_time), y0, method="DOP853", rtol=1e-10,
                    atol=1e-10, t_eval=t)
    assert sol.success
    return t, sol.y


def test_default_vehicle_has_the_papers_mass_properties():
    veh = Vehicle()
    assert (veh.mass, veh.Ixx, veh.Iyy, veh.Izz) == (MASS, IXX, IYY, IZZ)
    assert load_mission().vehicle == veh  # the packaged survey says the same
    assert get_optimizer(objective="effectiveness").vehicle == veh


@pytest.mark.parametrize("objective", ["effectiveness", "efficiency"])
def test_independent_forward_simulation_reproduces_the_default_trajectories(objective):
    res = get_optimizer(objective=objective).solve(AERO)
    assert res.success, res.message
    t, y = _independent_simulation(res, AERO, (IXX, IYY, IZZ))
    ref = res.sample(t)
    assert np.max(np.linalg.norm(y[0:3] - ref["position"].T, axis=0)) < 1e-3
    # attitude: the integrated rotation against the flat map's Euler angles
    Rs = Rotation.from_euler("ZXY", ref["attitude"]).as_matrix()
    err = [np.linalg.norm(Rotation.from_matrix(R.T @ y[6:15, i].reshape(3, 3)).as_rotvec())
           for i, R in enumerate(Rs)]
    assert math.degrees(max(err)) < 1e-3
    # with the plate estimate's inertias (4-20x larger) the same inputs do not fly it
    t, y = _independent_simulation(res, AERO, plate_inertia(), n=41)
    assert np.max(np.linalg.norm(y[0:3] - res.sample(t)["position"].T, axis=0)) > 1.0


def test_plate_inertia_is_an_explicit_option():
    plate = Vehicle.from_inertia_model("plate")
    assert plate.inertia == pytest.approx(plate_inertia())
    assert plate.Ixx / IXX > 4 and plate.Izz / IZZ > 4  # the estimate the paper replaces
    assert Vehicle.from_inertia_model("paper") == Vehicle()
    assert Vehicle().inertia == pytest.approx(PAPER_INERTIA)
    # the plate's inertia carries its mass
    assert Vehicle.from_inertia_model("plate", mass=5.0).Ixx == pytest.approx(2 * plate.Ixx)
    with pytest.raises(ValueError, match=r"vehicle.inertia must be one of \['paper', 'plate'\]"):
        Vehicle.from_inertia_model("sphere")
    with pytest.raises(ValueError, match=r"vehicle.Ixx: give either"):
        Vehicle.from_inertia_model("plate", Ixx=0.01)


def test_mission_file_selects_the_inertia_model():
    base = dict(inlet=[0, 0, 5], outlet=[0, 100, 5], targets=[{"position": [30, 40, 5]}])
    assert mission_from_dict(base).vehicle == Vehicle()
    plate = mission_from_dict(dict(base, vehicle={"inertia": "plate", "mass": 3.0}))
    assert plate.vehicle == Vehicle.from_inertia_model("plate", mass=3.0)
    given = mission_from_dict(dict(base, vehicle={"Ixx": 0.02}))
    assert (given.vehicle.Ixx, given.vehicle.Iyy) == (0.02, IYY)
    with pytest.raises(MissionError, match=r"vehicle.inertia: expected one of"):
        mission_from_dict(dict(base, vehicle={"inertia": "disc"}))
    with pytest.raises(MissionError, match=r"vehicle.Izz: give the inertias or vehicle.inertia"):
        mission_from_dict(dict(base, vehicle={"inertia": "plate", "Izz": 0.1}))


def test_inertia_changes_the_optimum():
    """Every torque and deflection depends on the inertia: the plate flies another optimum."""
    paper = get_optimizer(objective="efficiency").solve(AERO)
    mission = load_mission()
    heavy = mission.__class__(**{**mission.__dict__,
                                 "vehicle": Vehicle.from_inertia_model("plate")})
    plate = get_optimizer(heavy, objective="efficiency").solve(AERO)
    assert paper.success and plate.success
    assert abs(plate.maxima["deflection"] - paper.maxima["deflection"]) > 0.01 * paper.maxima[
        "deflection"]
