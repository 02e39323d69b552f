"""The flat map of the tailless UAS: flat outputs s = [p; psi] -> states and inputs.

Pure CasADi/numpy (``docs/modelling.md`` section 6). From the jet of the flat
outputs (velocity to snap of p, and psi with two derivatives):

* ``f_w = m (p'' + g e_z)``, ``f_psi = Rz(-psi) f_w``; roll
  ``phi = atan2(-f_psi_y, f_psi_z)`` (upright branch);
* ``f_phi = Rx(-phi) f_psi``, ``v_phi = Rx(-phi) Rz(-psi) v``; with
  ``t0 = tan(alpha_0)`` (the zero-lift angle: the body-normal force is
  ``-kL V (v_bz + t0 v_bx)``), ``A = f_phi_x + kL V (v_phi_x - t0 v_phi_z)``,
  ``B = f_phi_z + kL V (v_phi_z + t0 v_phi_x)``; pitch ``theta = atan2(-B, A)`` (the
  body-z force balance, linear in cos and sin theta, whatever the axial force) and
  thrust ``T = cos(theta) f_phi_x - sin(theta) f_phi_z - X(v_b)`` with the axial force
  ``X`` of :func:`~.dynamics.axial_force` (eq. 6a's ``-kD V v_bx`` without leading-edge
  suction);
* body rates and their derivatives by automatic differentiation along the jet
  (CasADi ``jtimes``), torque ``tau = I omega' + omega x I omega``, elevons from the
  roll and pitch torques, ``d1 - d2 = tau_x / (k_l V v_bx)``,
  ``d1 + d2 = tau_y / (k_m V v_bx)``;
* the yaw torque the elevons cannot make, ``r_z = tau_z - (k_n / k_l) tau_x``
  (one propeller: roll and yaw both scale with d1 - d2). With
  ``yaw_model='augmented'`` (default) it is an explicit virtual input (a drag
  rudder or split elevon), bounded and reported; ``'paper'`` treats [p; psi] as
  flat the way the paper does and drops it, so its trajectories are not flyable
  by eqs. 5-6 (a forward simulation misses by tens to hundreds of metres).

The jet enters in derivatives with respect to the normalized spline time tau with
the time scale ``s = tau_end / T_f`` as an input, so the map is built once and the
flight time can be a decision variable. The function is built once per vehicle and
cached; numeric evaluation uses a compiled copy when a C compiler exists
(:func:`numeric_flat_map`).
"""

import functools
import hashlib
import os
import pathlib
import shutil
import subprocess
import tempfile

import casadi as ca
import numpy as np

from .dynamics import NUM_COEFFICIENTS, Vehicle, axial_force, body_rates, coefficient_vector

#: Outputs of the flat map, in order.
FLAT_OUTPUTS = (
    "psi", "phi", "theta",            # attitude [rad]
    "wx", "wy", "wz",                 # body rates [rad/s]
    "thrust", "omega",                # [N], rotor speed [rad/s]
    "delta1", "delta2",               # elevons [rad]
    "yaw_torque",                     # r_z [N m]
    "alpha", "beta",                  # [rad]
    "speed", "vbx", "vby", "vbz",     # [m/s]
    "fpsi_y", "fpsi_z",               # specific-force components in the yaw frame [N]
    "A", "B",                         # the pitch equation's terms [N]
    "tau_x", "tau_y", "tau_z",        # body torques [N m]
)
INDEX = {name: i for i, name in enumerate(FLAT_OUTPUTS)}
JET_SIZE = 15  # v (3), a (3), jerk (3), snap (3), psi, psi', psi''


def _shift(jet):
    """d/dt of the jet, with zeros for the two derivatives it does not carry.

    The zeros only ever multiply partial derivatives that vanish (no output depends
    on the snap's or psi''s own derivatives), so the AD rates are exact.
    """
    return ca.vertcat(jet[3:12], ca.SX.zeros(3), jet[13], jet[14], ca.SX.zeros(1))


@functools.lru_cache(maxsize=8)
def flat_map(vehicle=None):
    """CasADi function of the flat map at one point.

    Signature ``F(jet_tau[15], s, k[8]) -> out[len(FLAT_OUTPUTS)]``: ``jet_tau`` holds
    the derivatives of p (orders 1-4) and psi (orders 0-2) with respect to tau,
    ``s = tau_end / T_f`` converts them to time derivatives, ``k = (kL, kD, k_l, k_m,
    k_n, alpha_0, kDi, suction)`` (alpha_0 in rad).

    Parameters
    ----------
    vehicle : Vehicle, optional

    Returns
    -------
    casadi.Function
    """
    veh = vehicle or Vehicle()
    jt = ca.SX.sym("jet_tau", JET_SIZE)
    s = ca.SX.sym("s")
    k = ca.SX.sym("k", NUM_COEFFICIENTS)
    kL, kD, k_l, k_m, k_n, alpha_0, kDi, suction = (k[i] for i in range(NUM_COEFFICIENTS))
    t0 = ca.tan(alpha_0)
    # time derivatives: order d scales with s^d
    jet = ca.vertcat(jt[0:3] * s, jt[3:6] * s ** 2, jt[6:9] * s ** 3, jt[9:12] * s ** 4,
                     jt[12], jt[13] * s, jt[14] * s ** 2)
    # build on a time-derivative jet symbol, then substitute
    J = ca.SX.sym("jet", JET_SIZE)
    v = J[0:3]
    acc = J[3:6]
    psi = J[12]
    speed = ca.sqrt(ca.sumsqr(v))
    fw = veh.mass * (acc + ca.vertcat(0, 0, veh.g))
    cps, sps = ca.cos(psi), ca.sin(psi)
    fpsi = ca.vertcat(cps * fw[0] + sps * fw[1], -sps * fw[0] + cps * fw[1], fw[2])
    vpsi = ca.vertcat(cps * v[0] + sps * v[1], -sps * v[0] + cps * v[1], v[2])
    phi = ca.atan2(-fpsi[1], fpsi[2])
    cph, sph = ca.cos(phi), ca.sin(phi)
    # Rx(-phi) applied to the yaw-frame vectors
    fphi = ca.vertcat(fpsi[0], cph * fpsi[1] + sph * fpsi[2], -sph * fpsi[1] + cph * fpsi[2])
    vphi = ca.vertcat(vpsi[0], cph * vpsi[1] + sph * vpsi[2], -sph * vpsi[1] + cph * vpsi[2])
    # the body-z balance s f_x + c f_z = -kL V (v_bz + t0 v_bx) with v_b = Ry(theta)^T v_phi
    A = fphi[0] + kL * speed * (vphi[0] - t0 * vphi[2])
    B = fphi[2] + kL * speed * (vphi[2] + t0 * vphi[0])
    theta = ca.atan2(-B, A)
    cth, sth = ca.cos(theta), ca.sin(theta)
    vbx = cth * vphi[0] - sth * vphi[2]
    vby = vphi[1]
    vbz = sth * vphi[0] + cth * vphi[2]
    thrust = cth * fphi[0] - sth * fphi[2] - axial_force(kL, kD, alpha_0, kDi, suction, speed,
                                                         vbx, vbz, ca)[0]

    # attitude rates along the jet, then body rates and their rates
    angles = ca.vertcat(psi, phi, theta)
    dangles = ca.jtimes(angles, J, _shift(J))
    w = ca.vertcat(*body_rates(phi, theta, dangles[0], dangles[1], dangles[2], lib=ca))
    dw = ca.jtimes(w, J, _shift(J))
    inertia = veh.inertia
    Iw = inertia * w
    tau = inertia * dw + ca.cross(w, Iw)
    q = speed * vbx
    d_diff = tau[0] / (k_l * q)   # d1 - d2
    d_sum = tau[1] / (k_m * q)    # d1 + d2
    r_z = tau[2] - k_n * q * d_diff
    omega = ca.sqrt(ca.fmax(thrust, 0) / veh.kT)
    alpha = ca.atan2(-vbz, vbx)
    beta = ca.asin(vby / speed)
    out = ca.vertcat(psi, phi, theta, w, thrust, omega, 0.5 * (d_sum + d_diff),
                     0.5 * (d_sum - d_diff), r_z, alpha, beta, speed, vbx, vby, vbz,
                     fpsi[1], fpsi[2], A, B, tau)
    out = ca.substitute(out, J, jet)
    return ca.Function("flat_map", [jt, s, k], [out], ["jet_tau", "s", "k"], ["out"])


def _cache_dir():
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return pathlib.Path(root) / "uas-codesign-mdao"


@functools.lru_cache(maxsize=8)
def numeric_flat_map(vehicle=None):
    """The flat map for numeric evaluation: compiled to C when a compiler exists.

    See :func:`compiled`; the compiled map evaluates about twice as fast as CasADi's
    interpreter. (The NLP inlines the symbolic map for its functions and Jacobian; its
    Hessian uses a compiled grid-point block, see ``TrajectoryOptimizer``.)
    """
    return compiled(flat_map(vehicle))


def compiled(function):
    """A CasADi SX function compiled to C, or the function itself without a compiler.

    The generated C is compiled once with the system's C compiler (``$CC``, else gcc
    or cc) into a per-user cache (``$XDG_CACHE_HOME/uas-codesign-mdao``), keyed by a
    hash of the source, and loaded with ``casadi.external``. Without a compiler, with
    a failing one, or with the environment variable ``UAS_CODESIGN_NO_COMPILE=1``, the
    interpreted function is returned: the same numbers, slower.

    Parameters
    ----------
    function : casadi.Function

    Returns
    -------
    casadi.Function
    """
    compiler = shutil.which(os.environ.get("CC", "gcc")) or shutil.which("cc")
    if os.environ.get("UAS_CODESIGN_NO_COMPILE") == "1" or compiler is None:
        return function
    name = function.name()
    gen = ca.CodeGenerator(f"{name}.c", {"with_header": False})
    gen.add(function)
    source = gen.dump()
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    cache = _cache_dir()
    library = cache / f"{name}_{digest}.so"
    try:
        if not library.exists():
            cache.mkdir(parents=True, exist_ok=True)
            with tempfile.TemporaryDirectory(dir=cache) as tmp:
                c_file = pathlib.Path(tmp) / f"{name}.c"
                c_file.write_text(source)
                built = pathlib.Path(tmp) / library.name
                subprocess.run([compiler, "-O1", "-shared", "-fPIC", "-o", str(built),
                                str(c_file)], check=True, capture_output=True, timeout=300)
                os.replace(built, library)  # atomic: concurrent builders do not collide
        return ca.external(name, str(library))
    except (OSError, subprocess.SubprocessError, RuntimeError):
        return function  # no working compiler: interpret


def evaluate(jet_tau, s, coefficients, vehicle=None):
    """Numeric flat map at many points.

    Parameters
    ----------
    jet_tau : ndarray (n, 15)
        Jets in tau-derivatives.
    s : float
        tau_end / T_f.
    coefficients : sequence of 8 floats
        (kL, kD, k_l, k_m, k_n, alpha_0, kDi, suction), see
        :func:`~uas_codesign_mdao.flight.dynamics.coefficient_vector`.
    vehicle : Vehicle, optional

    Returns
    -------
    dict of name -> ndarray (n,)
    """
    F = numeric_flat_map(vehicle)
    jet_tau = np.atleast_2d(np.asarray(jet_tau, dtype=float))
    out = np.array(F.map(jet_tau.shape[0])(jet_tau.T, s, coefficient_vector(coefficients)))
    return {name: out[i] for i, name in enumerate(FLAT_OUTPUTS)}
