r"""Obligation ``h-closed-loop``: the hybrid closed loop of ``th:StabProof``, by certificate.

The derivations (layer below) leave g.7, *asymptotic stability of the hybrid closed loop*,
undecided: it needs the reaching phase, which no symbolic identity covers.  This obligation
decides it with the closed-loop certificate (:mod:`.closed_loop`) and is written to ``proofs/``
beside the derivations by ``friwalk-verify derive`` (:func:`all_obligations`):

* **h.1** (the theorem as stated, over its corrected hypotheses H1-H4, without feasibility) is
  refuted when a δ satisfying H1-H4 (certified by :mod:`.hypotheses`) has a certified
  counterexample to convergence; the witness is :data:`WITNESS`, ``2.5 tanh(5 l)``, whose
  closed loop has a periodic orbit;
* **h.2** the paper's own δ = π/2·tanh(l̃) converges from every start of
  :math:`[-10, 10] \times [-\pi, \pi)` (certificate, lemma);
* **h.3** the corrected statement (the one-revolution lemma, with the premises the code checks)
  is a human argument over sympy-checked identities (status *argued*), its premises certified
  per δ by :func:`~friwalk_verify.certify.closed_loop.certificate.certify_closed_loop`;
* **h.4** the transition-graph theorem (:mod:`.cover`), argued, machine-checked per δ;
* **h.5** an instance with infeasible stretches, :data:`INSTANCE` on :data:`INSTANCE_DOMAIN`,
  proved by the transition graph.

The fixed prose of the obligation (titles, statements, methods, the arguments of h.3 and h.4) is
the catalogue ``statements/h-closed-loop.toml`` beside this module
(:mod:`friwalk_verify.derivations.prose`); the code here supplies the verdicts and what it computes.
"""

from __future__ import annotations

import functools
import math
from typing import Any

from friwalk_verify.outcomes import Status

__all__ = ["WITNESS", "closed_loop_obligation", "all_obligations"]

#: A δ that satisfies the corrected hypotheses H1-H4 and whose closed loop does not converge.
WITNESS = "2.5*tanh(5*l)"
DOMAIN = (-10.0, 10.0)


def _text() -> Any:
    """The catalogue ``statements/h-closed-loop.toml`` (:mod:`friwalk_verify.derivations.prose`)."""
    from friwalk_verify.derivations.prose import prose

    return prose("h-closed-loop", "friwalk_verify.certify.closed_loop")


def _fmt(x: float) -> str:
    return f"{x:.9g}"


def _bounds(cert: Any, reached: str, on: str) -> str:
    """The certificate's bounds as a step of a result (LaTeX)."""
    return (f"Bounds: reaching {reached} $\\tau \\le {_fmt(cert.reaching_time_bound or 0)}$; "
            f"the ball $|\\tilde l| \\le {cert.ball:g}${on} "
            f"$\\tau \\le {_fmt(cert.ball_time_bound or 0)}$; switches $\\le {cert.switch_bound}$")


def _h1() -> Any:
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.certify.theorem.hypotheses import HYPOTHESES, check_hypotheses
    from friwalk_verify.model.expression import parse_expression

    expr = parse_expression(WITNESS)
    found = check_hypotheses(expr, DOMAIN)
    hypotheses_hold = all(found[name].status is Status.PROVED for name in HYPOTHESES)
    cert = certify_closed_loop(expr, DOMAIN, timeout=120.0)
    counter = cert.counterexample or {}
    refuted = hypotheses_hold and cert.status is Status.REFUTED
    steps = [
        r"$\delta = 2.5\tanh(5\tilde l)$ on $\tilde l \in [-10, 10]$: "
        + ", ".join(f"{name} {found[name].status.value}" for name in HYPOTHESES)
        + " (interval arithmetic, `certify/theorem/hypotheses.py`).",
        f"Closed-loop certificate: {cert.status.value}. {cert.detail}",
    ]
    steps += [f"Event: {event}." for event in counter.get("events", ())]
    return _text().witness(
        "h.1",
        refuted=refuted,
        steps=tuple(steps),
        counterexample=(
            ("delta", WITNESS),
            ("exit point l", _fmt(counter.get("l", math.nan))),
            ("theta", _fmt(counter.get("theta", math.nan))),
        ),
    )


def _h2() -> Any:
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.model.canned import paper_delta

    cert = certify_closed_loop(paper_delta().expr, DOMAIN)
    proved = cert.status is Status.PROVED
    return _text().result(
        "h.2",
        status=Status.PROVED if proved else Status.INCONCLUSIVE,
        method=cert.method,
        steps=(
            cert.detail + ".",
            _bounds(cert, "the manifold", " on it") + ".",
        ),
        why="" if proved else cert.detail,
    )


def _identities() -> dict[str, bool]:
    """The symbolic steps of h.3, each checked by sympy (``simplify(lhs - rhs) == 0``)."""
    import sympy

    tau, th0, l0, x = sympy.symbols("tau theta_0 l_0 x", real=True)
    delta = sympy.Function("delta")
    checks: dict[str, bool] = {}
    for u in (1, -1):
        theta = th0 + u * tau
        ell = l0 - (sympy.cos(theta) - sympy.cos(th0)) / u
        checks[f"arc u={u:+d}: l' = sin(theta)"] = sympy.simplify(
            sympy.diff(ell, tau) - sympy.sin(theta)) == 0
        checks[f"arc u={u:+d}: l(tau + 2 pi) = l(tau)"] = sympy.simplify(
            ell.subs(tau, tau + 2 * sympy.pi) - ell) == 0
        checks[f"arc u={u:+d}: theta loses or gains 2 pi per revolution"] = sympy.simplify(
            theta.subs(tau, tau + 2 * sympy.pi) - theta - 2 * sympy.pi * u) == 0
        # c = theta + delta(l) along the arc; at the anti-manifold theta = pi - delta(l)
        c_rate = u + sympy.Derivative(delta(x), x) * sympy.sin(sympy.pi - delta(x))
        checks[f"anti-manifold u={u:+d}: c' = u + u_eq"] = sympy.simplify(
            c_rate - (u + sympy.Derivative(delta(x), x) * sympy.sin(delta(x)))) == 0
    # on M (theta = -delta(l)): l' = sin(theta) = -sin(delta), d(l^2/2)/dtau = -l sin(delta)
    checks["sliding: d(l^2/2)/dtau = -l sin(delta)"] = sympy.simplify(
        x * sympy.sin(-delta(x)) + x * sympy.sin(delta(x))) == 0
    return checks


def _h3() -> Any:
    checks = _identities()
    held = all(checks.values())
    return _text().result(
        "h.3",
        status=Status.ARGUED if held else Status.INCONCLUSIVE,
        steps=(
            r"Off the manifold the law turns at the limit: a unit circle (normalised), "
            r"$\tilde\theta = \tilde\theta_0 + u\tau$, $\tilde l = \tilde l_0 - (\cos\tilde\theta "
            r"- \cos\tilde\theta_0)/u$, so $\tilde l$ moves less than 2 and returns after "
            r"$\tau = 2\pi$, while $\tilde\theta$ changes by $2\pi u$: "
            r"$c = \tilde\theta + \delta(\tilde l)$ changes by $2\pi u$ per revolution "
            "(machine-checked).",
            r"At the anti-manifold $c = \pm\pi$ the rate is $c' = u + u_{eq}$ "
            r"(machine-checked), of the arc's own sign where $|u_{eq}| < 1$: it is never "
            r"crossed, so $c$ reaches 0 (the manifold) within one revolution, inside $R$ "
            "(argued: intermediate values of the continuous $c$).",
            r"On the manifold $|u_{eq}| < 1$: sliding, $\tilde l' = -\sin\delta(\tilde l)$, and "
            r"$\tfrac{d}{d\tau}\tfrac{\tilde l^2}{2} = -\tilde l\sin\delta(\tilde l) < 0$ "
            r"(machine-checked identity; the sign is the premise): $|\tilde l|$ decreases to a "
            r"zero of $\sin\delta$ in $R$, which is 0 (argued: monotone and bounded), and "
            r"$\tilde\theta = -\delta(\tilde l) \to -\delta(0) = 0$.",
            "Identities: " + "; ".join(f"{name}: {'holds' if ok else 'NOT shown'}"
                                        for name, ok in checks.items()) + ".",
        ),
        why="the combination of the steps is a human argument over all delta; its identities "
        "are machine-checked here and its premises are certified per delta"
        if held else "a symbolic identity of the argument was not shown by sympy",
    )


def _h4() -> Any:
    return _text().result("h.4", status=Status.ARGUED)


#: The instance of h.5: a δ with infeasible stretches (|u_eq| up to 1.04) on a small domain.
INSTANCE = "pi/2*tanh(1.25*l)"
INSTANCE_DOMAIN = (-2.0, 2.0)


def _h5() -> Any:
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.model.expression import parse_expression

    cert = certify_closed_loop(parse_expression(INSTANCE), INSTANCE_DOMAIN, timeout=600.0)
    proved = cert.status is Status.PROVED
    lo, hi = INSTANCE_DOMAIN
    return _text().result(
        "h.5",
        statement=r"For $\delta = \tfrac{\pi}{2}\tanh(1.25\,\tilde l)$, infeasible "
        r"($|u_{eq}| > 1$) on two stretches, every trajectory starting in "
        f"$[{lo:g}, {hi:g}]" r" \times [-\pi, \pi)$ converges to the origin (exact semantics, "
        r"straight path).",
        status=Status.PROVED if proved else Status.INCONCLUSIVE,
        method=cert.method,
        steps=(
            cert.detail + ".",
            _bounds(cert, "the basin", "")
            + f"; work {cert.evaluations} arc enclosures (effort {cert.effort}).",
        ),
        why="" if proved else cert.detail,
    )


@functools.cache
def closed_loop_obligation() -> Any:
    """The obligation ``h-closed-loop`` (five results), decided by the certificate."""
    return _text().obligation(results=(_h1(), _h2(), _h3(), _h4(), _h5()))


def all_obligations() -> tuple[Any, ...]:
    """The derivations' obligations and ``h-closed-loop``, sorted by id (what ``derive`` writes)."""
    from friwalk_verify.derivations.registry import derive_all

    return tuple(sorted((*derive_all(), closed_loop_obligation()), key=lambda ob: ob.id))
