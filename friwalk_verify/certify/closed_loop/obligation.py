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
    from friwalk_verify.derivations.obligation import Result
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
    return Result.from_witness(
        refuted=refuted,
        id="h.1",
        title="Theorem th:StabProof as stated: H1-H4 give asymptotic stability",
        statement=r"As printed (with the corrected hypotheses H1-H4 and no feasibility "
        r"condition): every $\delta$ satisfying them makes the origin of the hybrid closed "
        r"loop asymptotically stable.",
        method="interval arithmetic (python-flint arb): hypotheses certified, then a certified "
        "periodic orbit of the closed loop (arc enclosures, exit points of sliding), replayed "
        "in floating point",
        steps=tuple(steps),
        counterexample=(
            ("delta", WITNESS),
            ("exit point l", _fmt(counter.get("l", math.nan))),
            ("theta", _fmt(counter.get("theta", math.nan))),
        ),
        why="the witness was not decided",
        paper_statement=True,
    )


def _h2() -> Any:
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.derivations.obligation import Result
    from friwalk_verify.model.canned import paper_delta

    cert = certify_closed_loop(paper_delta().expr, DOMAIN)
    proved = cert.status is Status.PROVED
    return Result(
        id="h.2",
        title="The paper's delta: the walker converges from every start",
        statement=r"For $\delta = \tfrac{\pi}{2}\tanh\tilde l$, every trajectory starting in "
        r"$[-10, 10] \times [-\pi, \pi)$ stays in $[-12, 12] \times [-\pi, \pi)$ and converges "
        r"to the origin (exact semantics, straight path).",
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
    from friwalk_verify.derivations.obligation import Result

    checks = _identities()
    held = all(checks.values())
    return Result(
        id="h.3",
        title="Corrected statement (one-revolution lemma): feasible on the reach region",
        statement=r"Let $R = [\min(\tilde l_{lo}, 0) - 2, \max(\tilde l_{hi}, 0) + 2]$.  If "
        r"$\delta$ is continuous on $R$, $|\delta| < \pi$ and $\tilde l\,\delta(\tilde l) > 0$ "
        r"near $\tilde l = 0$ (so $\delta(0) = 0$), $\tilde l\,\sin\delta(\tilde l) > 0$ for "
        r"$\tilde l \ne 0$ in $R$, and $|u_{eq}| < 1$ on $R$, then every start in "
        r"$[\tilde l_{lo}, \tilde l_{hi}] \times [-\pi, \pi)$ stays in $R$ and converges to "
        r"$(0, 0)$.  (The premise $\tilde l\sin\delta > 0$ alone is not enough: "
        r"$\delta = \pi - \operatorname{atan}\tilde l$ satisfies it with $|u_{eq}| \le 0.385$, "
        r"and every start goes to $(0, -\pi)$, the path walked backwards; the premise at the "
        r"origin excludes it, and the code checks exactly these premises, cell by cell.)",
        status=Status.ARGUED if held else Status.INCONCLUSIVE,
        method="human argument over machine-checked identities (sympy: simplify(lhs - rhs) == "
        "0); the premises are certified per delta by certify_closed_loop "
        "(certify/closed_loop/certificate.py)",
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
    from friwalk_verify.derivations.obligation import Result

    return Result(
        id="h.4",
        title="Transition-graph theorem: convergence through infeasible stretches",
        statement=r"Let the manifold cells of $R$ be certified (sliding towards the path, "
        r"crossing with $|u_{eq}| > 1$, or an exit set between the two) and the basin of the "
        r"origin be certified.  Every trajectory from a point of a switching surface is fixed "
        r"by $\tilde l$ alone; build the graph whose nodes are cells of the manifold left "
        r"transversally, cells of the anti-manifold, and exit sets of sliding, each with its "
        r"turn, and whose edges are the certified enclosures of the arcs from a node to their "
        r"first landing (split by the cells it meets).  If every path of this graph from every "
        r"start box of $D$ ends in the basin, every start in $D$ stays in $R$ and converges "
        r"to $(0, 0)$, within the longest path's time plus the sliding time to the ball.  A "
        r"cycle of nodes with one successor each through an exit set is a periodic orbit.",
        status=Status.ARGUED,
        method="human argument (certify/closed_loop/cover.py); machine-checked per delta by "
        "certify_closed_loop, every edge an interval enclosure (python-flint arb)",
        steps=(
            r"Between switching surfaces the motion is a closed-form arc (h.3, step 1); a "
            r"landing on the manifold is sliding (a sliding cell), a transversal crossing "
            r"(a crossing cell: the law turns the other way), or an exit set; sliding moves "
            r"monotonically towards the path to the basin or to the exit set where "
            r"$|u_{eq}| = 1$, which it leaves tangentially turning with $\operatorname{sign} "
            r"u_{eq}$.",
            r"At the anti-manifold $c' = u + u_{eq}$ (h.3): where $|u_{eq}| > 1$ it is crossed "
            r"and the law turns the other way; where the sign of $c'$ is not certified both "
            r"continuations are followed (the graph over-approximates).",
            r"Each edge encloses every motion it stands for, so every trajectory is a path of "
            r"the graph; a path with no cycle that ends in the basin has finitely many edges, "
            r"each of certified bounded time.",
            r"On the anti-manifold the law is the selection $e = \operatorname{wrap}(c) = -\pi$, "
            r"$u = +1$ (turn left), not the set-valued Filippov solution: at "
            r"$(\tilde l, c) = (\tilde l, \pm\pi)$ where $|u_{eq}| < 1$ the anti-manifold "
            r"repels and a set-valued solution may stay on it; the theorem is for the law as "
            r"specified (docs/conventions.md).",
        ),
        why="a statement over all delta; each instance is decided by certify_closed_loop",
    )


#: The instance of h.5: a δ with infeasible stretches (|u_eq| up to 1.04) on a small domain.
INSTANCE = "pi/2*tanh(1.25*l)"
INSTANCE_DOMAIN = (-2.0, 2.0)


def _h5() -> Any:
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
    from friwalk_verify.derivations.obligation import Result
    from friwalk_verify.model.expression import parse_expression

    cert = certify_closed_loop(parse_expression(INSTANCE), INSTANCE_DOMAIN, timeout=600.0)
    proved = cert.status is Status.PROVED
    lo, hi = INSTANCE_DOMAIN
    return Result(
        id="h.5",
        title="A design with infeasible stretches converges (transition graph)",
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
    from friwalk_verify.derivations.obligation import Obligation

    return Obligation(
        id="h-closed-loop",
        title="The hybrid closed loop, decided by certificate",
        label="th:StabProof",
        statement=r"Asymptotic stability of the hybrid closed loop (g.7), decided by the "
        r"closed-loop certificate instead of left open.",
        steps=(r"Exact (Filippov) semantics of the one path-following law; straight path.",),
        results=(_h1(), _h2(), _h3(), _h4(), _h5()),
        method="interval arithmetic certificates (certify/closed_loop/); second routes: "
        "floating-point replay of the periodic orbit, simulation (tests)",
    )


def all_obligations() -> tuple[Any, ...]:
    """The derivations' obligations and ``h-closed-loop``, sorted by id (what ``derive`` writes)."""
    from friwalk_verify.derivations.registry import derive_all

    return tuple(sorted((*derive_all(), closed_loop_obligation()), key=lambda ob: ob.id))
