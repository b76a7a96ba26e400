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
* **h.3** the corrected statement -- H1, H2, H4 and :math:`|u_{eq}| < 1` on the reach region
  imply convergence -- is the lemma's human argument (status *argued*), machine-checked per δ by
  :func:`~friwalk_verify.certify.closed_loop.certificate.certify_closed_loop`.
"""

from __future__ import annotations

import math
from typing import Any

from friwalk_verify.outcomes import Status

__all__ = ["WITNESS", "closed_loop_obligation", "all_obligations"]

#: A δ that satisfies the corrected hypotheses H1-H4 and whose closed loop does not converge.
WITNESS = "2.5*tanh(5*l)"
DOMAIN = (-10.0, 10.0)


def _fmt(x: float) -> str:
    return f"{x:.9g}"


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
    return Result(
        id="h.1",
        title="Theorem th:StabProof as stated: H1-H4 give asymptotic stability",
        statement=r"As printed (with the corrected hypotheses H1-H4 and no feasibility "
        r"condition): every $\delta$ satisfying them makes the origin of the hybrid closed "
        r"loop asymptotically stable.",
        status=Status.REFUTED if refuted else Status.INCONCLUSIVE,
        method="interval arithmetic (python-flint arb): hypotheses certified, then a certified "
        "periodic orbit of the closed loop (arc enclosures, exit points of sliding), replayed "
        "in floating point",
        steps=tuple(steps),
        counterexample=(
            ("delta", WITNESS),
            ("exit point l", _fmt(counter.get("l", math.nan))),
            ("theta", _fmt(counter.get("theta", math.nan))),
        ) if refuted else (),
        why="" if refuted else "the witness was not decided",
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
            f"Bounds: reaching the manifold $\\tau \\le {_fmt(cert.reaching_time_bound or 0)}$; "
            f"the ball $|\\tilde l| \\le {cert.ball:g}$ on it "
            f"$\\tau \\le {_fmt(cert.ball_time_bound or 0)}$; switches $\\le {cert.switch_bound}$.",
        ),
        why="" if proved else cert.detail,
    )


def _h3() -> Any:
    from friwalk_verify.derivations.obligation import Result

    return Result(
        id="h.3",
        title="Corrected statement: with feasibility on the reach region, H1, H2, H4 suffice",
        statement=r"If $\delta$ is continuous, $\tilde l\,\sin\delta(\tilde l) > 0$ for "
        r"$\tilde l \ne 0$ and $|u_{eq}| < 1$ on $R = [\tilde l_{lo} - 2, \tilde l_{hi} + 2]$ "
        r"(with 0 in it), every start in $[\tilde l_{lo}, \tilde l_{hi}] \times [-\pi, \pi)$ "
        r"converges.",
        status=Status.ARGUED,
        method="human argument (the lemma of certify/closed_loop/certificate.py); "
        "machine-checked per delta by certify_closed_loop",
        steps=(
            r"Off the manifold the law turns at the limit: a circle of radius $R$, along which "
            r"$c = \tilde\theta + \delta(\tilde l)$ loses $2\pi$ per revolution and $\tilde l$ "
            r"moves less than 2.",
            r"At the anti-manifold $c = \pm\pi$ the rate is $\mp 1 + u_{eq}$, of the arc's own "
            r"sign, so it is never crossed; hence $c$ reaches 0 within one revolution.",
            r"There $|u_{eq}| < 1$: sliding, $\tilde l' = -\sin\delta(\tilde l)$ decreases "
            r"$|\tilde l|$ to 0 and $\tilde\theta = -\delta(\tilde l) \to 0$ (g.6).",
        ),
        why="a statement over all delta: no finite computation checks it; each instance is "
        "decided by certify_closed_loop, whose lemma branch applies exactly these steps",
    )


def closed_loop_obligation() -> Any:
    """The obligation ``h-closed-loop`` (three results), decided by the certificate."""
    from friwalk_verify.derivations.obligation import Obligation

    return Obligation(
        id="h-closed-loop",
        title="The hybrid closed loop, decided by certificate",
        label="th:StabProof",
        statement=r"Asymptotic stability of the hybrid closed loop (g.7), decided by the "
        r"closed-loop certificate instead of left open.",
        steps=(r"Exact (Filippov) semantics of the one path-following law; straight path.",),
        results=(_h1(), _h2(), _h3()),
        method="interval arithmetic certificates (certify/closed_loop/certificate.py); "
        "second routes: floating-point replay of the periodic orbit, simulation (tests)",
    )


def all_obligations() -> tuple[Any, ...]:
    """The derivations' obligations and ``h-closed-loop``, sorted by id (what ``derive`` writes)."""
    from friwalk_verify.derivations.registry import derive_all

    return tuple(sorted((*derive_all(), closed_loop_obligation()), key=lambda ob: ob.id))
