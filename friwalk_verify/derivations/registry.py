"""The registry of obligations, and the status recorded for each of their results.

:data:`EXPECTED_STATUS` is the status each (sub-)result had when ``proofs/`` was last
regenerated and reviewed; ``friwalk-verify derive --check`` fails when a fresh derivation gives a
different one.  Refuted entries are findings about the paper (statements printed in the paper
that do not hold), not failures of the toolkit.
"""

from __future__ import annotations

from collections.abc import Callable

from friwalk_verify.derivations.obligation import Obligation
from friwalk_verify.outcomes import Status

__all__ = ["OBLIGATION_IDS", "EXPECTED_STATUS", "EXPECTED_OBLIGATION_STATUS", "derive_all",
           "status_differences"]

#: The obligation ids, in order (one ``proofs/<id>.md`` each).
OBLIGATION_IDS: tuple[str, ...] = (
    "a-frenet-model",
    "b-wheels-brakes",
    "c-manoeuvres",
    "d-boundaries",
    "e-lyapunov",
    "f-feasibility",
    "g-theorem-1",
)

P, R, I, S, A = Status.PROVED, Status.REFUTED, Status.INCONCLUSIVE, Status.SAMPLED, Status.ARGUED

#: Recorded status of every result, keyed ``"<obligation id>/<result id>"``.
EXPECTED_STATUS: dict[str, Status] = {
    "a-frenet-model/a.1": P,
    "a-frenet-model/a.2": P,
    "a-frenet-model/a.3": P,
    "a-frenet-model/a.4": R,  # paper: the omega_tilde line of eq. kin (c' gamma -> c' gamma^2)
    "a-frenet-model/a.5": P,
    "b-wheels-brakes/b.1": P,
    "b-wheels-brakes/b.2": P,
    "b-wheels-brakes/b.3": R,  # paper: "in all the cases of active braking system omega = v/R"
    "b-wheels-brakes/b.4": P,
    "c-manoeuvres/c.1": P,
    "c-manoeuvres/c.2": P,
    "c-manoeuvres/c.3": P,
    "d-boundaries/d.1": P,
    "d-boundaries/d.2": P,
    "d-boundaries/d.3": P,
    "d-boundaries/d.4": S,
    "d-boundaries/d.5": R,  # paper: trajectory E approaches with theta_tilde = +delta (sympy)
    "e-lyapunov/e.1": P,
    "e-lyapunov/e.2": P,
    "e-lyapunov/e.3": P,
    "e-lyapunov/e.4": R,  # paper: the Lyapunov argument covers every initial condition
    "e-lyapunov/e.5": P,
    "e-lyapunov/e.6": R,  # paper: V' < 0 "whenever theta_tilde = delta(l_tilde)"
    "f-feasibility/f.1": P,
    "f-feasibility/f.2": P,
    "f-feasibility/f.3": R,  # paper: |delta_dot| <= v/R suffices (false on curved paths)
    "f-feasibility/f.4": P,
    "f-feasibility/f.5": S,
    "g-theorem-1/g.1": A,  # paper: the printed hypotheses are mutually inconsistent (argued)
    "g-theorem-1/g.2": R,  # paper: pi/2 tanh violates the printed monotonicity clause
    "g-theorem-1/g.3": P,
    "g-theorem-1/g.4": P,
    "g-theorem-1/g.5": P,
    "g-theorem-1/g.6": A,  # the convergence step is a human argument
    "g-theorem-1/g.7": I,  # decided in h-closed-loop (certify/closed_loop/obligation.py)
    "h-closed-loop/h.1": R,  # paper: H1-H4 give asymptotic stability (2.5 tanh(5 l) cycles)
    "h-closed-loop/h.2": P,
    "h-closed-loop/h.3": Status.ARGUED,
    "h-closed-loop/h.4": Status.ARGUED,
    "h-closed-loop/h.5": Status.PROVED,
}

#: Recorded summary status of each obligation.
EXPECTED_OBLIGATION_STATUS: dict[str, Status] = {
    "a-frenet-model": R,
    "b-wheels-brakes": R,
    "c-manoeuvres": P,
    "d-boundaries": R,
    "e-lyapunov": R,
    "f-feasibility": R,
    "g-theorem-1": R,
    "h-closed-loop": R,
}


def _derivers() -> dict[str, Callable[[], Obligation]]:
    from friwalk_verify.derivations import (
        boundaries,
        feasibility,
        frenet,
        lyapunov,
        manoeuvres,
        theorem,
        wheels,
    )

    return {
        "a-frenet-model": frenet.derive,
        "b-wheels-brakes": wheels.derive,
        "c-manoeuvres": manoeuvres.derive,
        "d-boundaries": boundaries.derive,
        "e-lyapunov": lyapunov.derive,
        "f-feasibility": feasibility.derive,
        "g-theorem-1": theorem.derive,
    }


def derive_all() -> tuple[Obligation, ...]:
    """Run every derivation; the obligations in :data:`OBLIGATION_IDS` order."""
    derivers = _derivers()
    out = []
    for oid in OBLIGATION_IDS:
        obligation = derivers[oid]()
        if obligation.id != oid:  # pragma: no cover - a wiring bug
            raise AssertionError(f"deriver for {oid} returned {obligation.id}")
        out.append(obligation)
    return tuple(out)


def status_differences(obligations: tuple[Obligation, ...]) -> list[str]:
    """Every result or obligation whose fresh status differs from the recorded one."""
    diffs = []
    seen = set()
    for ob in obligations:
        want = EXPECTED_OBLIGATION_STATUS.get(ob.id)
        if want is not ob.status:
            got = ob.status.value
            diffs.append(f"{ob.id}: status {got}, recorded {want.value if want else 'none'}")
        for r in ob.results:
            key = f"{ob.id}/{r.id}"
            seen.add(key)
            want_r = EXPECTED_STATUS.get(key)
            if want_r is not r.status:
                rec = want_r.value if want_r else "none"
                diffs.append(f"{key}: status {r.status.value}, recorded {rec}")
    for key in sorted(set(EXPECTED_STATUS) - seen):
        diffs.append(f"{key}: recorded but not derived")
    return diffs
