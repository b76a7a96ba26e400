"""Obligation a-frenet-model, second route: integrate the Cartesian unicycle with scipy around a
circle and a clothoid and compare with the Frenet model of the derivation."""

from __future__ import annotations

import math

import numpy as np
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from friwalk_verify.derivations import frenet
from friwalk_verify.derivations.symbols import normalised_rhs
from friwalk_verify.model.kinematics import frenet_rhs
from friwalk_verify.outcomes import Status

V = 0.5  # m/s


def omega_of_t(t: float) -> float:
    """An arbitrary smooth yaw-rate input (rad/s)."""
    return 0.4 * math.sin(1.3 * t) + 0.15


def omega_dot_of_t(t: float) -> float:
    return 0.4 * 1.3 * math.cos(1.3 * t)


def integrate_cartesian(pose0: np.ndarray, t_end: float, ts: np.ndarray) -> np.ndarray:
    def rhs(t: float, q: np.ndarray) -> list[float]:
        return [V * math.cos(q[2]), V * math.sin(q[2]), omega_of_t(t)]

    sol = solve_ivp(rhs, (0.0, t_end), pose0, t_eval=ts, rtol=1e-11, atol=1e-12)
    assert sol.success
    return sol.y.T


class Clothoid:
    """theta_d(s) = c0 s + c1 s^2 / 2 from the origin along X_w (c1 = 0: a circle)."""

    def __init__(self, c0: float, c1: float) -> None:
        self.c0, self.c1 = c0, c1

    def c(self, s: float) -> float:
        return self.c0 + self.c1 * s

    def theta_d(self, s: float) -> float:
        return self.c0 * s + 0.5 * self.c1 * s * s


def integrate_frenet(path: Clothoid, s0l0th0: tuple[float, float, float], t_end: float,
                     ts: np.ndarray) -> np.ndarray:
    """Integrate the derived Frenet equations (a.1, a.3) together with the path point P(s)."""
    s0, l0, th0 = s0l0th0
    # P(s0) by quadrature of the tangent
    sq = solve_ivp(lambda s, p: [math.cos(path.theta_d(s)), math.sin(path.theta_d(s))],
                   (0.0, s0), [0.0, 0.0], rtol=1e-12, atol=1e-13) if s0 > 0 else None
    p0 = sq.y[:, -1] if sq is not None else np.zeros(2)

    def rhs(t: float, y: np.ndarray) -> list[float]:
        s, l, th = y[0], y[1], y[2]
        gamma = V * math.cos(th) / (1.0 - path.c(s) * l)
        td = path.theta_d(s)
        return [gamma, V * math.sin(th), omega_of_t(t) - path.c(s) * gamma,
                math.cos(td) * gamma, math.sin(td) * gamma]

    sol = solve_ivp(rhs, (0.0, t_end), [s0, l0, th0, *p0], t_eval=ts, rtol=1e-11, atol=1e-12)
    assert sol.success
    s, l, th, xp, yp = sol.y
    td = np.array([path.theta_d(si) for si in s])
    return np.column_stack([xp - l * np.sin(td), yp + l * np.cos(td), th + td])


PATHS = [Clothoid(0.25, 0.0), Clothoid(0.0, 0.08), Clothoid(-0.1, 0.05)]


@settings(max_examples=15)
@given(
    path=st.sampled_from(PATHS),
    l0=st.floats(-1.0, 1.0),
    th0=st.floats(-1.2, 1.2),
    s0=st.floats(0.0, 1.0),
)
def test_frenet_model_reproduces_cartesian_unicycle(path: Clothoid, l0: float, th0: float,
                                                    s0: float) -> None:
    ts = np.linspace(0.0, 4.0, 9)
    frenet_poses = integrate_frenet(path, (s0, l0, th0), 4.0, ts)
    cart = integrate_cartesian(frenet_poses[0], 4.0, ts)
    assert np.max(np.abs(frenet_poses[:, :2] - cart[:, :2])) < 1e-7
    assert np.max(np.abs(np.sin(frenet_poses[:, 2] - cart[:, 2]))) < 1e-7


def test_measured_l_and_heading_error_on_a_circle_match_frenet_model() -> None:
    """Project the Cartesian trajectory onto a circular path in closed form and compare."""
    c = 0.25
    centre = np.array([0.0, 1.0 / c])  # path: circle through the origin, heading +X_w, left turn
    l0, th0 = 0.4, -0.3
    pose0 = np.array([0.0, l0, th0])  # at s = 0 the left normal is +Y_w
    ts = np.linspace(0.0, 5.0, 11)
    cart = integrate_cartesian(pose0, 5.0, ts)
    rel = cart[:, :2] - centre
    l_meas = 1.0 / c - np.hypot(rel[:, 0], rel[:, 1])
    theta_d = np.arctan2(rel[:, 1], rel[:, 0]) + math.pi / 2
    th_meas = np.angle(np.exp(1j * (cart[:, 2] - theta_d)))
    fre = integrate_frenet(Clothoid(c, 0.0), (0.0, l0, th0), 5.0, ts)
    # integrate the (l, theta) part of the derived model alone and compare with the measurement
    sol = solve_ivp(
        lambda t, y: [V * math.sin(y[1]),
                      omega_of_t(t) - c * V * math.cos(y[1]) / (1 - c * y[0])],
        (0.0, 5.0), [l0, th0], t_eval=ts, rtol=1e-11, atol=1e-12,
    )
    assert np.max(np.abs(sol.y[0] - l_meas)) < 1e-7
    assert np.max(np.abs(np.angle(np.exp(1j * (sol.y[1] - th_meas))))) < 1e-7
    assert fre.shape == (11, 3)


def test_omega_tilde_rate_derived_line_holds_and_printed_line_fails_on_clothoid() -> None:
    """d/dt (omega - c(s) gamma) by finite differences along an integrated clothoid run."""
    path = Clothoid(0.0, 0.5)
    h = 1e-4

    def rhs(t: float, y: np.ndarray) -> list[float]:
        s, l, th = y
        gamma = V * math.cos(th) / (1.0 - path.c(s) * l)
        return [gamma, V * math.sin(th), omega_of_t(t) - path.c(s) * gamma]

    sol = solve_ivp(rhs, (0.0, 2.0), [0.2, 0.1, 0.05], dense_output=True, rtol=1e-12,
                    atol=1e-13)

    def gamma_at(t: float) -> float:
        s, l, th = sol.sol(t)
        return V * math.cos(th) / (1.0 - path.c(s) * l)

    def omega_tilde(t: float) -> float:
        return omega_of_t(t) - path.c(sol.sol(t)[0]) * gamma_at(t)

    worst_derived, best_printed = 0.0, math.inf
    for t in (0.5, 1.0, 1.5):
        fd = (omega_tilde(t + h) - omega_tilde(t - h)) / (2 * h)
        s = sol.sol(t)[0]
        g = gamma_at(t)
        s_ddot = (gamma_at(t + h) - gamma_at(t - h)) / (2 * h)
        derived = omega_dot_of_t(t) - path.c(s) * s_ddot - path.c1 * g**2
        printed = omega_dot_of_t(t) - path.c(s) * s_ddot - path.c1 * g
        worst_derived = max(worst_derived, abs(fd - derived))
        best_printed = min(best_printed, abs(fd - printed))
    assert worst_derived < 1e-6
    assert best_printed > 0.05


def test_derivation_symbolic_rate_matches_numeric_at_counterexample() -> None:
    rate, sym = frenet.omega_tilde_rate()
    p = frenet.OMEGA_COUNTEREXAMPLE
    gamma = p["v"] * math.cos(p["theta_tilde"]) / (1 - p["c"] * p["l"])
    value = float(rate.subs({sym["N_over_J"]: p["N_over_J"], sym["c"]: p["c"],
                             sym["c_prime"]: p["c_prime"], sym["s_ddot"]: p["s_ddot"],
                             sym["gamma"]: gamma}))
    assert math.isclose(value, -p["c_prime"] * gamma**2)


@given(st.floats(-0.9, 0.9), st.floats(-3.0, 3.0), st.floats(-1.0, 1.0),
       st.floats(-0.5, 0.5))
def test_symbolic_normalised_model_matches_kinematics(l: float, th: float, u: float,
                                                      kappa: float) -> None:
    dl, dth = normalised_rhs(sympy.Float(l), sympy.Float(th), sympy.Float(u), sympy.Float(kappa))
    ndl, ndth, _ = frenet_rhs(l, th, u, kappa)
    assert math.isclose(float(dl), float(ndl), abs_tol=1e-12)
    assert math.isclose(float(dth), float(ndth), abs_tol=1e-12)


def test_obligation_statuses() -> None:
    ob = frenet.derive()
    assert ob.id == "a-frenet-model"
    assert [r.status for r in ob.results] == [Status.PROVED, Status.PROVED, Status.PROVED,
                                              Status.REFUTED, Status.PROVED]
    assert ob.result("a.4").paper_statement


@given(s=st.floats(0.0, 3.0), l=st.floats(-2.0, 2.0))
def test_jacobian_determinant_by_finite_differences(s: float, l: float) -> None:
    """a.2: det d p / d(s, l) = 1 - c(s) l on a clothoid, by central differences of p(s, l)."""
    path = Clothoid(0.1, 0.2)

    def p(si: float, li: float) -> np.ndarray:
        sol = solve_ivp(lambda x, q: [math.cos(path.theta_d(x)), math.sin(path.theta_d(x))],
                        (0.0, si), [0.0, 0.0], rtol=1e-12, atol=1e-13) if si > 0 else None
        base = sol.y[:, -1] if sol is not None else np.zeros(2)
        td = path.theta_d(si)
        return base + li * np.array([-math.sin(td), math.cos(td)])

    h = 1e-5
    s = max(s, 2 * h)
    ds = (p(s + h, l) - p(s - h, l)) / (2 * h)
    dl = (p(s, l + h) - p(s, l - h)) / (2 * h)
    det = ds[0] * dl[1] - ds[1] * dl[0]
    assert math.isclose(det, 1 - path.c(s) * l, abs_tol=1e-6)


def test_a4_refutation_rests_on_the_witness_not_on_a_failed_simplify(monkeypatch) -> None:
    """With simplify deciding nothing, a.4 is refuted only where the witness separates the
    printed and derived lines (c' != 0), and left undecided where it does not (c' = 0)."""
    monkeypatch.setattr(frenet, "is_identity", lambda *a, **k: False)
    assert frenet.derive().result("a.4").status is Status.REFUTED
    monkeypatch.setitem(frenet.OMEGA_COUNTEREXAMPLE, "c_prime", 0.0)
    a4 = frenet.derive().result("a.4")
    assert a4.status is Status.INCONCLUSIVE and a4.why and not a4.counterexample
