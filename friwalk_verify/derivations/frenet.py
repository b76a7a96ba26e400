r"""Obligation ``a-frenet-model``: the Frenet-frame model from the Cartesian unicycle (eq. ``kin``).

The walker's reference point is written as :math:`p = P(s) + l\,n(s)`, with :math:`P(s)` the
path point at arc length ``s``, :math:`t(s) = (\cos\theta_d, \sin\theta_d)` its tangent and
:math:`n(s) = (-\sin\theta_d, \cos\theta_d)` its left normal (so ``l > 0`` on the left,
:mod:`friwalk_verify.conventions`).  Differentiating and equating with the unicycle
:math:`\dot p = v(\cos\theta, \sin\theta)` gives :math:`\dot s` and :math:`\dot l`; the heading
error and its rate follow.  The paper's last line of ``kin`` is checked against the derived one.
"""

from __future__ import annotations

import sympy

from friwalk_verify.derivations.obligation import Obligation
from friwalk_verify.derivations.prose import prose
from friwalk_verify.derivations.symbols import normalised_rhs
from friwalk_verify.derivations.tools import eq_tex, is_identity, num

__all__ = ["derive", "omega_tilde_rate", "OMEGA_COUNTEREXAMPLE"]

#: The state at which the paper's omega_tilde line is evaluated against the derived one
#: (SI units): a clothoid with c = 0.2 1/m and c' = 0.5 1/m^2, walker on the path, aligned.
OMEGA_COUNTEREXAMPLE: dict[str, float] = {
    "v": 0.5,
    "l": 0.0,
    "theta_tilde": 0.0,
    "c": 0.2,
    "c_prime": 0.5,
    "N_over_J": 0.0,
    "s_ddot": 0.0,
}


def _cartesian_to_frenet() -> tuple[sympy.Expr, sympy.Expr, sympy.Expr, dict[str, sympy.Expr]]:
    """Solve the projected kinematics for ``s_dot`` and ``l_dot``; return them, the Jacobian
    determinant of ``(s, l) -> p`` and the symbols used."""
    t = sympy.Symbol("t", real=True)
    s = sympy.Function("s", real=True)(t)
    l = sympy.Function("l", real=True)(t)
    theta_d = sympy.Function("theta_d", real=True)
    c = sympy.Function("c", real=True)
    x_path = sympy.Function("X", real=True)
    y_path = sympy.Function("Y", real=True)
    v, theta_t = sympy.symbols("v tilde_theta", real=True)
    s_dot, l_dot = sympy.symbols("sdot ldot", real=True)

    p = sympy.Matrix(
        [x_path(s) - l * sympy.sin(theta_d(s)), y_path(s) + l * sympy.cos(theta_d(s))]
    )
    dp = p.diff(t)
    # the path is parametrised by arc length with tangent angle theta_d, and c = d theta_d/ds
    dp = dp.subs(
        {
            sympy.Derivative(x_path(s), s): sympy.cos(theta_d(s)),
            sympy.Derivative(y_path(s), s): sympy.sin(theta_d(s)),
            sympy.Derivative(theta_d(s), s): c(s),
        }
    )
    dp = dp.subs({sympy.Derivative(s, t): s_dot, sympy.Derivative(l, t): l_dot})
    theta = theta_t + theta_d(s)
    unicycle = sympy.Matrix([v * sympy.cos(theta), v * sympy.sin(theta)])
    sol = sympy.solve(list(dp - unicycle), [s_dot, l_dot], dict=True)
    (sol,) = sol
    s_l = sympy.Symbol("s", real=True)
    l_l = sympy.Symbol("l_SI", real=True)
    p_static = sympy.Matrix(
        [
            x_path(s_l) - l_l * sympy.sin(theta_d(s_l)),
            y_path(s_l) + l_l * sympy.cos(theta_d(s_l)),
        ]
    )
    jac = p_static.jacobian([s_l, l_l]).subs(
        {
            sympy.Derivative(x_path(s_l), s_l): sympy.cos(theta_d(s_l)),
            sympy.Derivative(y_path(s_l), s_l): sympy.sin(theta_d(s_l)),
            sympy.Derivative(theta_d(s_l), s_l): c(s_l),
        }
    )
    det = sympy.simplify(jac.det())
    simple = {
        s: sympy.Symbol("s", real=True),
        l: sympy.Symbol("l_SI", real=True),
    }
    s_dot_expr = sympy.simplify(sympy.expand_trig(sol[s_dot])).subs(simple)
    l_dot_expr = sympy.simplify(sympy.expand_trig(sol[l_dot])).subs(simple)
    c_s = c(sympy.Symbol("s", real=True))
    return s_dot_expr, l_dot_expr, det, {"v": v, "theta": theta_t, "c": c_s, "c_fun": c}


def omega_tilde_rate() -> tuple[sympy.Expr, dict[str, sympy.Symbol]]:
    r"""Derive :math:`\dot{\tilde\omega}` from :math:`\tilde\omega = \omega - c(s)\,\dot s`.

    Returns the expression in the symbols ``N_over_J`` (:math:`\dot\omega = N/J`), ``gamma``
    (:math:`\dot s`), ``s_ddot``, ``c`` and ``c_prime`` (:math:`c'(s)`), and those symbols.
    """
    t = sympy.Symbol("t", real=True)
    s = sympy.Function("s", real=True)(t)
    omega = sympy.Function("omega", real=True)(t)
    c = sympy.Function("c", real=True)
    names = "N_over_J gamma s_ddot c c_prime"
    n_j, gamma, s_dd, c_sym, cp_sym = sympy.symbols(names, real=True)
    omega_tilde = omega - c(s) * sympy.Derivative(s, t)
    rate = sympy.diff(omega_tilde, t)
    rate = rate.subs(
        {
            sympy.Derivative(omega, t): n_j,
            sympy.Derivative(s, (t, 2)): s_dd,
            sympy.Derivative(c(s), s): cp_sym,
        }
    )
    rate = rate.subs(sympy.Derivative(s, t), gamma).subs(c(s), c_sym)
    syms = {"N_over_J": n_j, "gamma": gamma, "s_ddot": s_dd, "c": c_sym, "c_prime": cp_sym}
    return sympy.expand(rate), syms


def derive() -> Obligation:
    """Derive and decide the obligation ``a-frenet-model``."""
    text = prose("a-frenet-model")
    s_dot, l_dot, det, sy = _cartesian_to_frenet()
    v, theta, c = sy["v"], sy["theta"], sy["c"]
    l = sympy.Symbol("l_SI", real=True)
    gamma_paper = v * sympy.cos(theta) / (1 - c * l)
    ok_s = is_identity(s_dot, gamma_paper)
    ok_l = is_identity(l_dot, v * sympy.sin(theta))
    r1 = text.identity(
        "a.1",
        holds=ok_s and ok_l,
        steps=(
            r"$p = P(s) + l\,n(s)$, $P'(s) = (\cos\theta_d, \sin\theta_d)$, "
            r"$n = (-\sin\theta_d, \cos\theta_d)$, $\theta_d'(s) = c(s)$.",
            r"$\dot p = v(\cos\theta, \sin\theta)$ is linear in $(\dot s, \dot l)$; solved:",
            "$$" + eq_tex(r"\dot s", s_dot) + r",\qquad " + eq_tex(r"\dot l", l_dot) + "$$",
            r"and $\dot s - \gamma$, $\dot l - v\sin\tilde\theta$ simplify to $0$.",
        ),
    )
    ok_det = is_identity(det, 1 - c * l)
    r2 = text.identity(
        "a.2",
        holds=ok_det,
        steps=("$$" + eq_tex(r"\det\frac{\partial p}{\partial(s,l)}", det) + "$$",),
    )
    # heading error rate and the omega_tilde line
    rate, sym = omega_tilde_rate()
    derived = sym["N_over_J"] - sym["c"] * sym["s_ddot"] - sym["c_prime"] * sym["gamma"] ** 2
    paper = sym["N_over_J"] - sym["c"] * sym["s_ddot"] - sym["c_prime"] * sym["gamma"]
    ok_rate = is_identity(rate, derived)
    r3 = text.identity(
        "a.3",
        holds=ok_rate,
        steps=(
            r"$\dot{\tilde\theta} = \dot\theta - \theta_d'(s)\,\dot s = \omega - c(s)\gamma$.",
            r"$\frac{d}{dt}\bigl(\omega - c(s)\dot s\bigr) = \dot\omega - c'(s)\dot s^2 "
            r"- c(s)\ddot s$ with $\dot\omega = N/J$, $\dot s = \gamma$:",
            "$$" + eq_tex(r"\dot{\tilde\omega}", rate) + "$$",
        ),
    )
    point = OMEGA_COUNTEREXAMPLE
    gamma_val = point["v"] * math_cos(point["theta_tilde"]) / (1 - point["c"] * point["l"])
    subs = {
        sym["N_over_J"]: point["N_over_J"],
        sym["c"]: point["c"],
        sym["c_prime"]: point["c_prime"],
        sym["s_ddot"]: point["s_ddot"],
        sym["gamma"]: gamma_val,
    }
    derived_val = float(derived.subs(subs))
    paper_val = float(paper.subs(subs))
    same = is_identity(paper, derived)
    # a failed simplify is not a refutation: the witness state must separate the lines
    separated = abs(derived_val - paper_val) > 1e-9
    r4 = text.witness(
        "a.4",
        holds=same,
        refuted=separated,
        steps=(
            "$$"
            + eq_tex(r"\text{printed} - \text{derived}", sympy.factor(paper - derived))
            + "$$",
            r"non-zero whenever $c' \neq 0$ and $\gamma \notin \{0, 1\}$; the printed term "
            r"$c'\gamma$ has units $\mathrm{m^{-1}s^{-1}}$, not $\mathrm{s^{-2}}$.",
        ),
        counterexample=(
            ("state (SI)", ", ".join(f"{k} = {num(v_)}" for k, v_ in sorted(point.items()))),
            ("gamma", num(gamma_val)),
            ("derived omega_tilde_dot", num(derived_val)),
            ("printed omega_tilde_dot", num(paper_val)),
        ),
    )
    # normalised model
    R = sympy.Symbol("R", positive=True)
    l_n, kappa, u = sympy.symbols("tilde_l kappa u", real=True)
    omega = u * v / R
    subs_n = {l: R * l_n, c: kappa / R}
    dl_dtau = (l_dot.subs(subs_n) / R) * (R / v)
    dth_dtau = ((omega - c * s_dot).subs(subs_n)) * (R / v)
    ds_dtau = (s_dot.subs(subs_n) / R) * (R / v)
    ref_l, ref_th = normalised_rhs(l_n, theta, u, kappa)
    ok_n = (
        is_identity(dl_dtau, ref_l)
        and is_identity(dth_dtau, ref_th)
        and is_identity(ds_dtau, sympy.cos(theta) / (1 - kappa * l_n))
    )
    r5 = text.identity(
        "a.5",
        holds=ok_n,
        steps=(
            "$$" + eq_tex(r"\frac{d\tilde l}{d\tau}", sympy.simplify(dl_dtau)) + "$$",
            "$$" + eq_tex(r"\frac{d\tilde\theta}{d\tau}", u + sympy.cancel(dth_dtau - u)) + "$$",
            "$$" + eq_tex(r"\frac{d\tilde s}{d\tau}", sympy.simplify(ds_dtau)) + "$$",
        ),
    )
    return text.obligation(results=(r1, r2, r3, r4, r5))


def math_cos(x: float) -> float:
    """``math.cos`` (kept local so that the module imports only sympy at top level)."""
    import math

    return math.cos(x)
