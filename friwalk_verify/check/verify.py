r"""``verify``: one approach function δ(l̃) in, one ``VerificationReport`` out.

The verdict answers the user's question -- *from every start of the domain, does the walker
reach the path and stay on it?* -- by the closed-loop certificate
(:func:`friwalk_verify.certify.closed_loop.certificate.certify_closed_loop`, exact semantics,
straight path, starts :math:`[\tilde l_{lo}, \tilde l_{hi}] \times [-\pi, \pi)`):

* ``"verified"`` when closed-loop convergence is *proved* on the domain;
* ``"refuted"`` when a certified counterexample exists (an equilibrium off the path, a start
  that slides out of the reach region, a periodic orbit);
* ``"inconclusive"`` otherwise (the undecided start boxes are listed).

The stability obligations of Theorem ``th:StabProof`` (corrected reading; the walker is steered
to :math:`\tilde\theta = -\delta(\tilde l)`: the four hypotheses of
:mod:`friwalk_verify.certify.theorem.hypotheses` and the three Lyapunov certificates of
:mod:`friwalk_verify.certify.theorem.lyapunov`) and feasibility against the turning limit
(:mod:`friwalk_verify.certify.theorem.feasibility`) stay on the report as the evidence they are.
Simulation evidence (:func:`friwalk_verify.hybrid.simulation.simulate_batch`) is attached
unless ``simulation=False``.

Examples
--------
>>> report = verify("pi/2*tanh(l)", simulation=False, gain=False)
>>> str(report.verdict), report.feasible, round(report.turn_demand_max, 4)
('verified', True, 0.8355)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, ParamSpec, TypeVar

import numpy as np

from friwalk_verify.budget import Budget, BudgetExhausted, check_timeout
from friwalk_verify.check.domain import check_curvature_on_domain, check_real_on_domain
from friwalk_verify.check.evidence import SimulationEvidence, simulation_evidence
from friwalk_verify.check.gain import (
    DOMAIN_LIMIT,
    GainCertificate,
    gain_certificate,
    largest_feasible_gain,
)
from friwalk_verify.check.report import VerificationReport
from friwalk_verify.check.stages import run_stages, undecided
from friwalk_verify.conventions import WalkerParameters, normalise_curvature
from friwalk_verify.errors import (
    InvalidArgument,
    check_curvature,
    check_domain,
    check_flag,
    check_integer,
    check_progress,
)
from friwalk_verify.model.approach_function import ApproachFunction, check_approach_function
from friwalk_verify.model.expression_tree import check_derivative_cost
from friwalk_verify.model.numeric import check_working_precision
from friwalk_verify.model.turn_demand import max_turn_demand, worst_turn_demand
from friwalk_verify.outcomes import Outcome, Status, Verdict

__all__ = ["verify", "largest_feasible_gain", "STABILITY_OBLIGATIONS", "check_curves",
           "check_phase_trajectories"]

#: Grid of the sampled cross-check of the certified turn-demand bound.
_CROSS_CHECK_POINTS = 100_001
#: Largest ``|l_tilde|`` accepted in a domain.
_DOMAIN_LIMIT = DOMAIN_LIMIT
#: ``closed_loop`` of a report made with ``verify(..., closed_loop=False)``.
NOT_RUN_DETAIL = "not run: closed_loop=False (the feasibility question alone)"

#: The obligations whose proofs make a δ "verified".
STABILITY_OBLIGATIONS = (
    "hypotheses.continuous",
    "hypotheses.bounded",
    "hypotheses.monotone",
    "hypotheses.sign",
    "lyapunov.manifold",
    "lyapunov.sigma_R",
    "lyapunov.sigma_L",
)


def _cross_checked(
    cert: Any, delta: ApproachFunction, domain: tuple[float, float], kappa: float
) -> Any:
    """Attach the sampled maximum to the feasibility outcome; a sample above the certified
    bound is a bug, reported as an inconclusive outcome rather than hidden."""
    from dataclasses import replace

    sampled, where = max_turn_demand(delta, domain, kappa, n=_CROSS_CHECK_POINTS)
    outcome = cert.outcome
    extra = {**outcome.extra, "sampled_max": sampled, "sampled_argmax": where,
             "samples": _CROSS_CHECK_POINTS}
    if math.isfinite(sampled) and sampled > cert.bound * (1 + 1e-12) + 1e-12:
        outcome = Outcome(
            status=Status.INCONCLUSIVE,
            method=outcome.method,
            margin=outcome.margin,
            detail=f"internal disagreement: sampled |u_eq| = {sampled:.12g} at l = {where:.9g} "
            f"exceeds the certified bound {cert.bound:.12g}; please report this",
            extra=extra,
        )
    else:
        outcome = replace(outcome, extra=extra)
    return replace(cert, outcome=outcome)


_P = ParamSpec("_P")
_R = TypeVar("_R")


def _quiet_numpy(func: Callable[_P, _R]) -> Callable[_P, _R]:
    """Run ``func`` with numpy's floating-point warnings off: a non-finite value (``1/l`` at
    0, ``log`` of a negative number) is data the certificates and the report handle, never a
    RuntimeWarning spilled to stderr."""
    import functools

    @functools.wraps(func)
    def quiet(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        with np.errstate(all="ignore"):
            return func(*args, **kwargs)

    return quiet


@_quiet_numpy
def verify(
    delta: Any,
    *,
    domain: tuple[float, float] = (-10.0, 10.0),
    curvature: float | None = None,
    params: WalkerParameters | None = None,
    simulation: bool = True,
    seed: int = 0,
    sample: int = 200,
    gain: bool = True,
    closed_loop_timeout: float = 60.0,
    effort: int | None = None,
    progress: Any = None,
    timeout: float | None = None,
    closed_loop: bool = True,
) -> VerificationReport:
    """Verify an approach function δ(l̃) against Theorem ``th:StabProof`` and the turning limit.

    Parameters
    ----------
    delta : str, sympy.Expr or ApproachFunction
        δ in the variable ``l`` (normalised distance l̃); text goes through the allow-list
        parser.
    domain : (float, float)
        The interval of l̃ on which every claim is made.
    curvature : float or None
        Bound K (1/m) on the path curvature |c|; adds the path term of ``u_eq`` (κ = K·R).
    params : WalkerParameters or None
        Walker parameters (default: the documented assumed rollator).
    simulation : bool
        Attach simulation evidence (seeded, ``sample`` initial states).
    seed, sample : int
        Seed and size of the simulation sample.
    gain : bool
        Also bracket the largest feasible gain k of δ(k·l̃).
    closed_loop_timeout : float
        Seconds given to the box cover of the closed-loop certificate (the lemma and the
        refutations take a few seconds; undecided boxes are reported when it runs out).  A
        backstop only: the cover stops first on ``effort``.
    effort : int or None
        Work budget of the closed-loop certificate's box cover in arc enclosures (``None``: the
        default :data:`~friwalk_verify.certify.closed_loop.result.EFFORT`, 2500), the same on
        every machine: more effort decides no fewer start boxes.  At most 200,000.
    progress : callable or None
        ``progress(done, total)`` after each column of start boxes of the certificate (a
        progress bar; display only).
    timeout : float or None
        Time budget in seconds (``None``: none).  When it runs out, the obligations not yet
        decided are *inconclusive* (``budget`` in the report says where it ran out); those
        decided before are kept.  In the main thread a timer interrupts a long stage; elsewhere
        the budget is checked between stages.
    closed_loop : bool
        Run the closed-loop certificate, on which the verdict rests (default).  ``False``
        answers the feasibility question alone (``assert_feasible``, the ``feasible`` and
        ``turn_demand_margin`` properties of ``ci``): feasibility, hypotheses and Lyapunov
        obligations are certified, the box cover is not run, and the verdict is
        *inconclusive* with ``closed_loop`` saying so.

    Returns
    -------
    VerificationReport
    """
    from friwalk_verify.certify.theorem.feasibility import certify_feasibility
    from friwalk_verify.certify.theorem.hypotheses import (
        HYPOTHESES,
        PRINTED_HYPOTHESES,
        check_hypotheses,
    )
    from friwalk_verify.certify.theorem.lyapunov import lyapunov_outcomes

    af = check_approach_function(delta)
    domain = check_domain("domain", domain, limit=_DOMAIN_LIMIT)
    curvature = check_curvature(curvature)
    if params is None:
        params = WalkerParameters()
    elif not isinstance(params, WalkerParameters):
        raise InvalidArgument("params", params, "a WalkerParameters")
    check_integer("sample", sample, 1, 100_000)
    check_integer("seed", seed, 0, 2**32 - 1, expected="an integer in [0, 2**32 - 1]")
    kappa = check_curvature_on_domain(curvature, domain, params)
    check_real_on_domain(af, domain)
    from friwalk_verify.certify.closed_loop.result import EFFORT, MAX_EFFORT

    if effort is None:
        effort = EFFORT
    elif isinstance(effort, bool) or not isinstance(effort, int) or not 1 <= effort <= MAX_EFFORT:
        raise InvalidArgument("effort", effort, f"an integer in [1, {MAX_EFFORT}]")
    for flag, value in (("closed_loop", closed_loop), ("simulation", simulation),
                        ("gain", gain)):
        check_flag(flag, value)  # gain="no" ran the gain search
    check_progress(progress)
    cover_timeout = check_timeout("closed_loop_timeout", closed_loop_timeout)
    if cover_timeout is None:
        raise InvalidArgument("closed_loop_timeout", None, "a number of seconds in (0, 86400]")
    budget = Budget.start(check_timeout("timeout", timeout))
    # structural bounds first, so that the budget is rarely what ends a run
    check_derivative_cost(af.expr, text=af.text)
    check_working_precision(af.expr, domain, text=af.text)

    done: dict[str, Any] = {}
    stages: list[tuple[str, Any]] = [
        ("feasibility", lambda: _cross_checked(
            certify_feasibility(af.expr, domain, kappa_max=kappa), af, domain, kappa)),
        ("hypotheses", lambda: check_hypotheses(af.expr, domain)),
        ("lyapunov", lambda: lyapunov_outcomes(
            af.expr, domain, {name: done["hypotheses"][name] for name in HYPOTHESES})),
    ]
    if closed_loop:
        # the verdict rests on this stage: it runs before the evidence stages, with the box
        # cover's own timeout capped by what is left of the budget
        stages.append(("closed_loop", lambda: _closed_loop(
            af, domain, kappa, min(cover_timeout, budget.remaining()), effort, progress)))
    if gain:
        stages.append(("gain", lambda: gain_certificate(af.expr, domain, kappa)))
        if closed_loop and not kappa:
            from friwalk_verify.check.gain import largest_proved_gain

            stages.append(("proved_gain", lambda: largest_proved_gain(
                af.expr, domain, done, effort, min(cover_timeout, budget.remaining()))))
    if simulation:
        stages.append(("simulation",
                       lambda: simulation_evidence(af, domain, params, seed, sample)))
    done, elapsed, exhausted = run_stages(stages, budget, done)
    feas = done.get("feasibility") or _undecided_feasibility(exhausted, domain)
    if "hypotheses" in done:
        found = done["hypotheses"]
    else:
        found = {name: undecided(exhausted) for name in (*HYPOTHESES, *PRINTED_HYPOTHESES)}
    hypotheses = {name: found[name] for name in HYPOTHESES}
    printed = {name: found[name] for name in PRINTED_HYPOTHESES}
    lyapunov = done.get("lyapunov") or {name.split(".")[1]: undecided(exhausted)
                                         for name in STABILITY_OBLIGATIONS
                                         if name.startswith("lyapunov.")}
    gain_cert = done.get("gain") if gain else None
    if gain and gain_cert is None:
        gain_cert = GainCertificate.of(undecided(exhausted), None, None)
    sim = done.get("simulation") if simulation else None
    if simulation and sim is None:
        sim = SimulationEvidence(status=Status.NOT_RUN, method="simulate_batch",
                                 detail=undecided(exhausted).detail)
    budget_note = None if exhausted is None else {
        "timeout": exhausted.seconds, "exhausted_during": exhausted.stage,
        "decided": sorted(done)}
    from friwalk_verify.certify.closed_loop.certificate import not_decided

    closed = done.get("closed_loop") or not_decided(
        domain, kappa_max=kappa, detail=undecided(exhausted).detail if closed_loop else
        NOT_RUN_DETAIL)
    verdict = {Status.PROVED: Verdict.VERIFIED, Status.REFUTED: Verdict.REFUTED}.get(
        closed.status, Verdict.INCONCLUSIVE)
    return VerificationReport(
        expression=af.text,
        verdict=verdict,
        feasible=feas.outcome.status is Status.PROVED,
        domain=domain,
        hypotheses=hypotheses,
        printed_theorem=printed,
        lyapunov=lyapunov,
        feasibility=feas.outcome,
        turn_demand_bound=feas.bound,
        turn_demand_max=feas.maximum,
        turn_demand_argmax=feas.argmax,
        infeasible_intervals=feas.infeasible_intervals,
        infeasible_intervals_complete=feas.intervals_decided,
        undecided_intervals=feas.undecided_intervals,
        undefined_at=feas.undefined_at,
        endpoint_tolerance=feas.endpoint_tolerance,
        largest_feasible_gain=gain_cert,
        curvature=curvature,
        simulation=sim,
        parameters=params.to_dict(),
        closed_loop=closed,
        largest_proved_gain=done.get("proved_gain"),
        elapsed=elapsed,
        budget=budget_note,
    )


def _undecided_feasibility(exhausted: BudgetExhausted | None, domain: tuple[float, float]) -> Any:
    """A feasibility certificate that decides nothing (the budget ran out before it)."""
    from friwalk_verify.certify.theorem.feasibility import FeasibilityCertificate

    assert exhausted is not None
    return FeasibilityCertificate(
        outcome=undecided(exhausted), bound=math.inf, maximum=math.nan, argmax=math.nan,
        infeasible_intervals=(), endpoint_tolerance=0.0, intervals_decided=False,
        undecided_intervals=(domain,), undefined_at=(), scope="", kappa_max=0.0,
    )


def _closed_loop(
    af: ApproachFunction, domain: tuple[float, float], kappa: float, timeout: float,
    effort: int, progress: Any,
) -> Any:
    """The closed-loop certificate (for every path within the normalised curvature bound)."""
    from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop

    return certify_closed_loop(af.expr, domain, timeout=timeout, kappa_max=kappa, effort=effort,
                               progress=progress)


@_quiet_numpy
def check_curves(report: VerificationReport, *, n: int = 2001) -> dict[str, np.ndarray]:
    """Sampled curves for the figures of ``check --report`` (display only, not evidence).

    Returns ``l``, ``delta``, ``u_eq`` (worst case over the curvature bound) on ``n`` points of
    the domain, and the Controlled-branch curves ``sigma_R``/``sigma_L`` as ``theta`` arrays.
    """
    af = check_approach_function(report.expression)
    lo, hi = report.domain
    l = np.linspace(lo, hi, n)
    kappa = float(normalise_curvature(report.curvature or 0.0, report.walker_parameters()))
    with np.errstate(all="ignore"):  # an unbounded slope at a point shows as a gap in the plot
        delta = af.value(l)
    return {"l": l, "delta": delta, "u_eq": worst_turn_demand(af, l, kappa)}


@_quiet_numpy
def check_phase_trajectories(report: VerificationReport) -> list[np.ndarray]:
    """Closed-loop trajectories ``ys (T, 2)`` for the phase portrait of ``check --report``.

    Fifteen exact-mode runs (display only, not evidence) from a 5 x 3 grid of starts in
    ``l in domain clipped to [-4, 4]``, ``theta in {-2.5, 0, 2.5}``. A simulator failure is raised,
    never skipped.
    """
    from friwalk_verify.hybrid.simulation import simulate

    lo, hi = report.domain
    out = []
    for l0 in np.linspace(max(lo, -4.0), min(hi, 4.0), 5):
        for th0 in (-2.5, 0.0, 2.5):
            traj = simulate(delta=report.expression, l=float(l0), theta=float(th0), max_time=40.0)
            out.append(np.asarray(traj.ys))
    return out
