r"""One evaluator per property of a project file (the routines behind ``friwalk-verify ci``).

* ``verified``, ``feasible``, ``turn_demand_margin``: one
  :func:`friwalk_verify.check.verify.verify` call per candidate (cached in :class:`_Context`);
  the turn demand on the approach manifold (eq. ``kin`` with ``theta_tilde = -delta``:
  ``u_eq = delta' sin delta + kappa cos delta / (1 - kappa l)``, feasible where ``|u_eq| <= 1``)
  is cross-checked on a grid;
* ``converged_fraction`` (exact) and ``switching_rate`` (sampled data):
  :func:`friwalk_verify.hybrid.simulation.simulate_batch`;
* ``length_ratio``: the simulator against :func:`friwalk_verify.optimal.dubins_line.dubins_to_line`.

Heavy modules are imported inside the evaluators, so the ``ci`` command stays cheap to load.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from friwalk_verify.budget import BudgetExhausted
from friwalk_verify.ci.config import Candidate, Requirement
from friwalk_verify.ci.results import PropertyResult
from friwalk_verify.conventions import WalkerParameters, normalise_curvature
from friwalk_verify.model.turn_demand import max_turn_demand
from friwalk_verify.outcomes import Status, Verdict

__all__ = ["EVALUATORS", "PropertyContext"]

#: Grid of the independent cross-check of the certified turn-demand bound.
_CROSS_CHECK_POINTS = 4001


def _fmt(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.4g}"


@dataclass
class PropertyContext:
    """Per-candidate cache: one ``verify`` call serves three properties."""

    candidate: Candidate
    params: WalkerParameters
    seed: int
    _report: Any = field(default=None)
    _failure: BaseException | None = field(default=None)
    _closed_loop: bool = field(default=False)

    def report(self, *, closed_loop: bool = True) -> Any:
        """The candidate's ``VerificationReport`` (a failure is cached and raised again).

        ``closed_loop=False`` (the feasibility properties) skips the closed-loop cover unless
        the candidate also requires ``verified``, whose full report then serves all three.
        """
        if self._failure is not None:
            raise self._failure
        if self._report is not None and (self._closed_loop or not closed_loop):
            return self._report
        closed_loop = closed_loop or any(r.name == "verified" for r in self.candidate.requirements)
        try:
            from friwalk_verify.check.verify import verify

            self._report = verify(
                self.candidate.delta,
                domain=self.candidate.domain,
                curvature=self.candidate.curvature,
                params=self.params,
                simulation=False,
                seed=self.seed,
                gain=False,
                closed_loop=closed_loop,
            )
            self._closed_loop = closed_loop
            budget = getattr(self._report, "budget", None)
            if budget and self._report.verdict != "refuted":  # a refutation stands
                raise BudgetExhausted(str(budget["exhausted_during"]),
                                      float(budget["timeout"]))
        except (Exception, BudgetExhausted) as exc:  # (a BaseException: named)
            self._failure = exc
            raise
        return self._report


def _result(ctx: PropertyContext, req: Requirement, *, measured: float | str | None,
            measured_text: str | None = None, error: bool = False, **kw: Any) -> PropertyResult:
    """The :class:`PropertyResult` of requirement ``req`` of ``ctx``'s candidate, evaluated
    (``error=False``) unless told; ``measured_text`` is a text ``measured`` itself, a number
    to 4 significant digits."""
    if measured_text is None:
        measured_text = measured if isinstance(measured, str) else _fmt(measured)
    return PropertyResult(candidate=ctx.candidate.name, name=req.name, bound=req.bound_text(),
                          line=req.line, measured=measured, measured_text=measured_text,
                          error=error, **kw)


def _simulated(ctx: PropertyContext, req: Requirement, mode: str,
               **options: Any) -> tuple[np.ndarray, Any]:
    """``req``'s initial states and the :func:`~friwalk_verify.hybrid.simulation.simulate_batch`
    of ``ctx``'s candidate from them (straight path)."""
    from friwalk_verify.hybrid.simulation import simulate_batch

    states = req.initial_states()
    return states, simulate_batch(delta=ctx.candidate.delta, initial_states=states, mode=mode,
                                  params=ctx.params, **options)


def _verified(ctx: PropertyContext, req: Requirement) -> PropertyResult:
    report = ctx.report()
    verdict = Verdict(str(report.verdict))
    obligations = {**report.hypotheses, **report.lyapunov}
    open_ = [f"{name} {o.status.value}: {o.detail}" for name, o in obligations.items()
             if o.status is not Status.PROVED]
    closed = getattr(report, "closed_loop", None)  # a fake report may have none
    status, why = ("not run", "no certificate") if closed is None else (
        closed.status.value, closed.detail)
    # the verdict rests on the closed-loop certificate, not on the theorem's obligations
    detail = (f"verdict {verdict.value}: closed-loop certificate {status} ({why}); theorem "
              "obligations, which do not "
              "decide it: " + ("; ".join(open_) if open_ else f"all {len(obligations)} proved"))
    return _result(ctx, req, measured=verdict.value, passed=verdict is Verdict.VERIFIED,
                   status=verdict.status, method="friwalk_verify.check.verify.verify",
                   detail=detail)


def _feasible(ctx: PropertyContext, req: Requirement) -> PropertyResult:
    report = ctx.report(closed_loop=False)
    outcome = report.feasibility
    feasible = report.feasible is True and outcome.status is Status.PROVED
    text = {Status.PROVED: "feasible", Status.REFUTED: "infeasible"}.get(outcome.status,
                                                                          "inconclusive")
    intervals = ", ".join(f"[{a:.4g}, {b:.4g}]" for a, b in report.infeasible_intervals)
    detail = outcome.detail + (f"; |u_eq| > 1 on l in {intervals}" if intervals else "")
    return _result(ctx, req, measured=text, passed=feasible, status=outcome.status,
                   method=outcome.method, detail=detail)


def _grid_turn_demand(ctx: PropertyContext) -> tuple[float, float]:
    """Second route: max |u_eq| on a grid (sampled, a lower bound of the true maximum)."""
    kappa = float(normalise_curvature(ctx.candidate.curvature or 0.0, ctx.params))
    return max_turn_demand(ctx.candidate.delta, ctx.candidate.domain, kappa,
                           n=_CROSS_CHECK_POINTS)


def _turn_demand_margin(ctx: PropertyContext, req: Requirement) -> PropertyResult:
    """``1 - max |u_eq|``: proved from the certified upper bound, refuted from an attained
    value; the bound is cross-checked against an independent grid evaluation."""
    report = ctx.report(closed_loop=False)
    bound = float(report.turn_demand_bound)
    attained = float(report.turn_demand_max)
    method = "friwalk_verify.check.verify.verify (interval bound); cross-checked on a grid"
    grid_max, grid_at = _grid_turn_demand(ctx)
    if "internal disagreement" in report.feasibility.detail:  # verify's own cross-check failed
        raise RuntimeError(f"cross-check failed: {report.feasibility.detail}")
    if not math.isfinite(bound) or max(grid_max, attained) > bound * (1.0 + 1e-9) + 1e-12:
        raise RuntimeError(
            f"cross-check failed: |u_eq| = {max(grid_max, attained):.12g} attained (grid at "
            f"l = {grid_at:.6g}) exceeds the certified bound {bound:.12g}")
    margin = 1.0 - bound
    assert req.bound is not None
    if margin >= req.bound:
        return _result(ctx, req, measured=margin, passed=True, status=Status.PROVED, method=method,
                       detail=f"certified max |u_eq| <= {bound:.6g}; attained "
                       f"{attained:.6g} at l = {float(report.turn_demand_argmax):.4g}")
    attained = max(attained, grid_max)
    status = Status.REFUTED if 1.0 - attained < req.bound else Status.INCONCLUSIVE
    return _result(ctx, req, measured=margin, passed=False, status=status, method=method,
                   detail=f"|u_eq| = {attained:.6g} attained (margin {1.0 - attained:.4g}); "
                   f"certified bound {bound:.6g}")


def _converged_fraction(ctx: PropertyContext, req: Requirement) -> PropertyResult:
    _, batch = _simulated(ctx, req, "exact")
    fraction = float(batch.converged_fraction)
    check = float(np.mean(np.asarray(batch.converged, dtype=bool)))
    if not math.isclose(fraction, check, abs_tol=1e-12):
        raise RuntimeError(f"converged_fraction {fraction} disagrees with mean(converged) {check}")
    n_ok = int(np.sum(batch.converged))
    detail = f"{n_ok}/{req.samples} initial states converged (seed {req.seed})"
    bad = np.asarray(batch.counterexamples).reshape(-1, 2)
    if len(bad):
        detail += f"; e.g. (l, theta) = ({bad[0, 0]:.4g}, {bad[0, 1]:.4g}) did not"
    assert req.bound is not None
    return _result(ctx, req, measured=fraction, passed=fraction >= req.bound,
                   status=Status.SAMPLED,
                   method="friwalk_verify.hybrid.simulation.simulate_batch (exact, straight path)",
                   detail=detail)


def _switching_rate(ctx: PropertyContext, req: Requirement) -> PropertyResult:
    """Steady-state switches per second in sampled-data mode (zero-order hold at
    ``sample_rate`` Hz), the worst over the sample; at most one switch per sample period."""
    assert req.sample_rate is not None and req.bound is not None
    states, batch = _simulated(ctx, req, "sampled", sample_rate=req.sample_rate)
    per_tau = np.asarray(batch.switch_rate, dtype=float)  # per unit tau = |v| t / R
    per_second = per_tau * ctx.params.turning_limit  # d tau / d t = |v| / R
    if per_second.shape != (req.samples,) or not np.all(np.isfinite(per_second)):
        raise RuntimeError(f"switch_rate of shape {per_second.shape} with non-finite entries")
    if np.any(per_second > req.sample_rate * (1.0 + 1e-9)):  # one switch per sample, at most
        raise RuntimeError(f"switch rate {per_second.max():.6g}/s exceeds the sample rate "
                           f"{req.sample_rate:g} Hz")
    i = int(np.argmax(per_second))
    rate = float(per_second[i])
    return _result(ctx, req, measured=rate, passed=rate <= req.bound, status=Status.SAMPLED,
                   method="friwalk_verify.hybrid.simulation.simulate_batch "
                   f"(sampled, {req.sample_rate:g} Hz, straight path)",
                   detail=f"switches per second in the final window, worst of {req.samples} "
                   f"(seed {req.seed}) at (l, theta) = ({states[i, 0]:.4g}, {states[i, 1]:.4g})")


def _length_ratio(ctx: PropertyContext, req: Requirement) -> PropertyResult:
    from friwalk_verify.optimal.dubins_line import dubins_to_line

    states, batch = _simulated(ctx, req, "exact")
    lengths = np.asarray(batch.length, dtype=float)
    reference = np.array([dubins_to_line(float(l), float(th)).length for l, th in states])
    if np.any(reference <= 0.0) or np.any(~np.isfinite(reference)):
        raise RuntimeError("optimal reference length not positive and finite")
    converged = np.asarray(batch.converged, dtype=bool)
    # Second route: no path reaches the path aligned in less than the minimum length; the
    # slack covers stopping at the convergence ball instead of the origin (an S-turn of
    # length 2 sqrt(ball) for a lateral offset ball; 0.1 is ample for ball <= 1e-3).
    short = converged & (lengths < reference - 0.1)
    if np.any(short):
        j = int(np.flatnonzero(short)[0])
        raise RuntimeError(f"simulated length {lengths[j]:.6g} is below the minimum length "
                           f"{reference[j]:.6g} from (l, theta) = ({states[j, 0]:.6g}, "
                           f"{states[j, 1]:.6g}): simulator and optimum disagree")
    ratios = np.where(converged, lengths / reference, np.inf)
    i = int(np.argmax(ratios))
    ratio = float(ratios[i])
    assert req.bound is not None
    return _result(ctx, req, measured=ratio, passed=ratio <= req.bound,
                   status=Status.SAMPLED,
                   method="simulate_batch (exact, straight path) / "
                   "optimal.dubins_line.dubins_to_line (closed form)",
                   detail=f"max length / optimal length over {req.samples} initial states "
                   f"(seed {req.seed}), at (l, theta) = ({states[i, 0]:.4g}, {states[i, 1]:.4g})")


def _band(ctx: PropertyContext, req: Requirement, name: str) -> PropertyResult:
    """The certified-band properties (:mod:`friwalk_verify.ci.band_properties`)."""
    from friwalk_verify.ci.band_properties import evaluate

    return _result(ctx, req, **evaluate(name, ctx.candidate, req, ctx.params))


EVALUATORS: Mapping[str, Callable[[PropertyContext, Requirement], PropertyResult]] = {
    "verified": _verified,
    "feasible": _feasible,
    "turn_demand_margin": _turn_demand_margin,
    "converged_fraction": _converged_fraction,
    "switching_rate": _switching_rate,
    "length_ratio": _length_ratio,
    "band_within": lambda ctx, req: _band(ctx, req, "band_within"),
    "tolerates_delay": lambda ctx, req: _band(ctx, req, "tolerates_delay"),
    "min_rate": lambda ctx, req: _band(ctx, req, "min_rate"),
    "tolerates_speed": lambda ctx, req: _band(ctx, req, "tolerates_speed"),
    "tolerates_curvature": lambda ctx, req: _band(ctx, req, "tolerates_curvature"),
}
