r"""Synthesis of a feasible, fastest approach function ``delta(l_tilde)`` by a linear program.

On the approach manifold ``theta_tilde = -delta(l_tilde)`` the walker needs the turn demand
(:func:`friwalk_verify.model.kinematics.turn_demand_on_manifold`; the proof of ``th:StabProof``)

.. math::

    u_{eq} = \delta'\sin\delta + \frac{\kappa\cos\delta}{1-\kappa\tilde l}
           = -\frac{d\cos\delta}{d\tilde l} + \frac{\kappa\cos\delta}{1-\kappa\tilde l},

which is **linear in** ``c = cos(delta)``.  We ask for ``|u_eq| <= 1 - margin`` for every path
curvature ``|kappa| <= K`` (normalised), ``delta`` odd, ``delta(0) = 0``, non-decreasing (the
hypotheses of ``th:StabProof``) and ``0 <= delta <= delta_max``, and make the approach as steep
as possible (**fastest approach**: the largest ``delta`` pointwise, i.e. the least
``int c dl``).

The LP, on knots ``0 = x_0 < ... < x_n = L`` (``L = max|l|`` of the domain):

.. math::

    \min \sum_j w_j c_j \ \text{s.t.}\ c_0 = 1,\ c_{j+1} \le c_j,\ c_j \ge \cos\delta_{\max},\
    \frac{c_j - c_{j+1}}{x_{j+1}-x_j} + \frac{K c_j}{1 - K x_{j+1}} \le 1 - \text{margin}

(trapezoid weights ``w``; ``K c/(1 - K x) <= K c_j/(1 - K x_{j+1})`` on a piece since ``c``
decreases and ``1/(1 - K x)`` increases, so the curvature term is bounded conservatively).

Export.  ``cos(delta)`` piecewise linear in ``|l|`` would need ``sign``/``Abs`` to be odd and
``acos`` near 1 at the origin, both singular for interval certification.  The exported
function is instead piecewise linear in ``T = tan(delta/2)``, an odd function written with
``Max(0, l - x_j) - Max(0, -l - x_j)`` ramps (one kink per ramp, none at 0)::

    delta(l) = 2*atan(s_0*l + sum_j a_j*(Max(0, l - x_j) - Max(0, -l - x_j)))

With ``T' = s_j`` on a piece, ``u_eq = 4 s_j T/(1+T^2)^2 + K cos(delta)/(1 - K l)``, and the
maximum of ``T/(1+T^2)^2`` over the piece is known in closed form (it increases up to
``T = 1/sqrt(3)`` and decreases after), so the knot values ``T_j = tan(arccos(c_j)/2)`` of the LP
are repaired by a forward sweep: ``T_{j+1}`` is lowered, where needed, to the largest value whose
piece satisfies the bound **everywhere** on it.  The sweep only lowers ``delta``; the gap between
the LP's objective and the exported function's is reported.
"""

from __future__ import annotations

import math
from decimal import Decimal
from typing import Any

import numpy as np

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument, check_domain
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.turn_demand import max_turn_demand
from friwalk_verify.optimal.synthesis_result import SynthesisResult, SynthesisSettings
from friwalk_verify.outcomes import Outcome, SolverStatus, Status

__all__ = [ "synthesize_delta", "delta_text"]

#: Safety gap below ``1 - margin`` used by the LP, so that float rounding of the exported
#: coefficients and the certification tolerance cannot push the certified bound over.
SLACK = 1e-6
#: Grid of the sampled max |u_eq| of the exported text (evidence beside the certified bound).
_SAMPLED_POINTS = 20001


def _num(x: float) -> str:
    text = f"{x:.15g}"
    return f"({text})" if text.startswith("-") else text


def _slopes(knots: np.ndarray, t_values: np.ndarray) -> list[Decimal]:
    """Piece slopes of ``T`` rounded to 15 digits as exact decimals, ``>= 0``, then ``0``.

    Consecutive slopes within ``1e-9`` relative are made equal (the feasibility slack
    ``SLACK`` absorbs the change; the exported function is what gets verified).
    """
    raw = np.diff(t_values) / np.diff(knots)
    out: list[Decimal] = []
    for v in raw:
        v = max(float(v), 0.0)
        if out and abs(v - float(out[-1])) <= 1e-9 * max(v, 1e-3):
            out.append(out[-1])  # collinear pieces (e.g. the linear tail): one ramp, not many
        else:
            out.append(Decimal(f"{v:.15g}"))
    return out + [Decimal(0)]


def delta_text(knots: np.ndarray, t_values: np.ndarray) -> str:
    """``2*atan(T(l))`` with ``T`` the odd piecewise-linear interpolant of ``(knots, t_values)``.

    ``knots[0]`` must be 0 and ``t_values[0]`` 0; ``T`` is constant beyond ``knots[-1]``.  The
    slopes are rounded to 15 significant digits first and the ramp coefficients are their exact
    decimal differences, so every slope of the exported ``T`` is exactly ``>= 0`` and the tail
    slope exactly 0 (the parser reads decimals as exact rationals).
    """
    slopes = _slopes(knots, t_values)
    terms = [f"{slopes[0]}*l"]
    for j in range(1, len(slopes)):
        change = slopes[j] - slopes[j - 1]
        if change != 0:
            x = _num(knots[j])
            coef = f"({change})" if change < 0 else f"{change}"
            terms.append(f"{coef}*(Max(0,l-{x})-Max(0,-l-{x}))")
    return "2*atan(" + " + ".join(terms) + ")"


def exported_tan_half(knots: np.ndarray, t_values: np.ndarray) -> np.ndarray:
    """Knot values of ``T`` as exported by :func:`delta_text` (after slope rounding)."""
    slopes = np.array([float(v) for v in _slopes(knots, t_values)[:-1]])
    return np.concatenate([[0.0], np.cumsum(slopes * np.diff(knots))])


def _f_max(t0: float, t1: float) -> float:
    """``max T/(1+T^2)^2`` over ``[t0, t1]`` (``0 <= t0 <= t1``), in closed form."""
    peak = 1.0 / math.sqrt(3.0)
    f = lambda t: t / (1.0 + t * t) ** 2  # noqa: E731
    return f(peak) if t0 <= peak <= t1 else max(f(t0), f(t1))


def _piece_demand(t0: float, t1: float, dx: float, kappa: float, x1: float) -> float:
    """Upper bound of ``|u_eq|`` on a piece where ``T`` goes linearly from ``t0`` to ``t1``."""
    c0 = (1.0 - t0 * t0) / (1.0 + t0 * t0)
    return 4.0 * (t1 - t0) / dx * _f_max(t0, t1) + kappa * c0 / (1.0 - kappa * x1)


def _repair_t(knots: np.ndarray, cos_values: np.ndarray, limit: float, kappa: float,
              t_max: float) -> tuple[np.ndarray, list[int]]:
    """Knot values of ``T = tan(delta/2)``: the LP's, lowered where a piece would be infeasible.

    Also returns the pieces ``j`` where not even a flat piece meets ``limit`` (the curvature
    term alone exceeds it): there the exported function would violate the bound.
    """
    from scipy.optimize import brentq

    target = np.tan(np.arccos(np.clip(cos_values, -1.0, 1.0)) / 2.0)
    out = np.zeros(knots.size)
    bad: list[int] = []
    for j in range(knots.size - 1):
        dx, x1, t0 = knots[j + 1] - knots[j], knots[j + 1], out[j]
        want = min(max(float(target[j + 1]), t0), t_max)
        if _piece_demand(t0, want, dx, kappa, x1) <= limit:
            out[j + 1] = want
            continue
        g = lambda t: _piece_demand(t0, t, dx, kappa, x1) - limit  # noqa: E731, B023
        if g(t0) > 0.0:  # not even a flat piece fits (curvature term alone too large)
            out[j + 1] = t0
            bad.append(j)
            continue
        t = brentq(g, t0, want, xtol=1e-15)
        while g(t) > 0.0:
            t = math.nextafter(t, t0)
        out[j + 1] = t
    return out, bad


def _solve_lp(
    knots: np.ndarray, c_min: float, limit: float, kappa: float, solver: str
) -> tuple[SolverStatus, np.ndarray | None, float | None]:
    import cvxpy as cp

    n = knots.size
    dx = np.diff(knots)
    c = cp.Variable(n)
    w = np.zeros(n)
    w[:-1] += dx / 2
    w[1:] += dx / 2
    factor = kappa * dx / (1.0 - kappa * knots[1:])
    cons = [
        c[0] == 1.0,
        c >= c_min,
        c[1:] <= c[:-1],
        c[:-1] - c[1:] + cp.multiply(factor, c[:-1]) <= limit * dx,
    ]
    problem = cp.Problem(cp.Minimize(w @ c), cons)
    try:
        with _quiet_stdout():
            problem.solve(solver=solver)
    except (cp.error.SolverError, ValueError) as exc:  # ValueError: cvxpy cannot unpack an
        # UNKNOWN status of the solver (seen with |l| ~ 1e300): a failed solve, not a crash
        return SolverStatus(f"solver_error: {' '.join(str(exc).split())[:200]}"), None, None
    if problem.status != cp.OPTIMAL:
        return SolverStatus(str(problem.status)), None, None
    return SolverStatus.OPTIMAL, np.asarray(c.value, dtype=float), float(problem.value)


class _quiet_stdout:  # noqa: N801 - a context manager
    """Silence C-level writes to file descriptor 1 (HiGHS prints a banner on first use)."""

    def __enter__(self) -> None:
        import os
        import sys

        sys.stdout.flush()
        self.saved = os.dup(1)
        self.null = os.open(os.devnull, os.O_WRONLY)
        os.dup2(self.null, 1)

    def __exit__(self, *exc: object) -> None:
        import os

        os.dup2(self.saved, 1)
        os.close(self.saved)
        os.close(self.null)


def synthesize_delta(
    *,
    domain: tuple[float, float],
    margin: float,
    curvature: float = 0.0,
    settings: SynthesisSettings | None = None,
    verify: bool = True,
    params: Any = None,
) -> SynthesisResult:
    """Synthesise the fastest feasible monotone odd ``delta`` by an LP, then verify it.

    Parameters
    ----------
    domain : (float, float)
        Interval of ``l_tilde`` (normalised) on which feasibility is required; the LP runs on
        ``[0, max(|lo|, |hi|)]`` and ``delta`` is odd.
    margin : float
        Feasibility margin in ``[0, 1)``: ``|u_eq| <= 1 - margin``.
    curvature : float
        Bound ``K`` (1/m) on the path curvature, as in ``friwalk-verify check --curvature``;
        normalised by the walker's turning radius, ``kappa = K R``.
    settings : SynthesisSettings, optional
    verify : bool
        Certify the exported expression with :func:`friwalk_verify.check.verify.verify`.
    params : WalkerParameters, optional
        For ``R`` (default: the documented rollator).
    """

    settings = settings or SynthesisSettings()
    params = params or WalkerParameters()
    from friwalk_verify.check.gain import DOMAIN_LIMIT

    lo, hi = check_domain("domain", domain, limit=DOMAIN_LIMIT)
    if isinstance(margin, bool) or not isinstance(margin, int | float) or not 0 <= margin < 1:
        raise InvalidArgument("margin", margin, "a number in [0, 1)")
    if not isinstance(curvature, int | float) or not math.isfinite(curvature) or curvature < 0:
        raise InvalidArgument("curvature", curvature, "a finite curvature bound >= 0 (1/m)")
    from friwalk_verify.check.domain import check_curvature_on_domain, floor3

    kappa = check_curvature_on_domain(curvature, (lo, hi), params)
    big = max(abs(lo), abs(hi))
    limit = (1.0 - float(margin)) - SLACK
    knots = big * np.linspace(0.0, 1.0, settings.knots) ** 2  # dense near the origin
    c_min = math.cos(settings.delta_max)
    method = "friwalk_verify.check.verify.verify"
    not_run = Outcome(status=Status.NOT_RUN, method=method, detail="not requested")

    def failed(why: str) -> Outcome:  # the LP gave no delta: say so, never "not requested"
        return Outcome(status=Status.NOT_RUN, method=method,
                       detail=f"no delta to verify: the synthesis failed ({why})")

    nan = np.full(knots.size, np.nan)
    if kappa >= limit:
        return SynthesisResult(
            status=SolverStatus.INFEASIBLE_AT_ORIGIN, text=None, knots=knots, cos_delta=nan,
            tan_half=nan,
            margin=float(margin), kappa_max=kappa, domain=(lo, hi), objective=None,
            exported_objective=None, max_sampled_turn_demand=None,
            verification=failed(
                f"the path term alone needs |u_eq| >= kappa = K R = {kappa:.6g} at l = 0, "
                f"more than 1 - margin = {1.0 - float(margin):.6g}; lower --curvature "
                f"below {floor3((1.0 - float(margin) - SLACK) / params.turning_radius):g} 1/m "
                "or --margin"),
        )
    status, values, objective = _solve_lp(knots, c_min, limit, kappa, settings.solver)
    if values is None:
        return SynthesisResult(
            status=status, text=None, knots=knots, cos_delta=nan, tan_half=nan,
            margin=float(margin), kappa_max=kappa, domain=(lo, hi), objective=None,
            exported_objective=None, max_sampled_turn_demand=None,
            verification=failed(f"LP status {status}"),
        )
    # a slowly rising tail instead of a flat one: delta' > 0 strictly, so that monotonicity
    # (th:StabProof) is certifiable by intervals (a derivative that is exactly 0 is not)
    t_hi = math.tan(settings.delta_max / 2.0)
    t_lo = math.tan((settings.delta_max - settings.tail_gap) / 2.0)
    tail = t_lo + (t_hi - t_lo) * knots / big
    lp_t = np.tan(np.arccos(np.clip(values, -1.0, 1.0)) / 2.0)
    target = np.cos(2.0 * np.arctan(np.minimum(lp_t, tail)))
    t_values, bad = _repair_t(knots, target, limit, kappa, t_hi)
    if bad:  # a failure, never an answer: some piece cannot meet the bound
        return SynthesisResult(
            status=SolverStatus.INFEASIBLE_AFTER_REPAIR, text=None, knots=knots, cos_delta=values,
            tan_half=t_values, margin=float(margin), kappa_max=kappa, domain=(lo, hi),
            objective=objective, exported_objective=None, max_sampled_turn_demand=None,
            verification=failed("some piece cannot meet the bound after the export repair"),
        )
    text = delta_text(knots, t_values)
    t_values = exported_tan_half(knots, t_values)
    from friwalk_verify.model.expression import MAX_LENGTH

    if len(text) > MAX_LENGTH:
        return SynthesisResult(
            status=SolverStatus.EXPRESSION_TOO_LONG, text=None, knots=knots, cos_delta=values,
            tan_half=t_values, margin=float(margin), kappa_max=kappa, domain=(lo, hi),
            objective=objective, exported_objective=None, max_sampled_turn_demand=None,
            verification=failed(f"the exported expression is longer than {MAX_LENGTH} "
                                "characters; use fewer --knots"),
        )
    exported_c = (1.0 - t_values**2) / (1.0 + t_values**2)
    dx = np.diff(knots)
    weights = np.concatenate([dx / 2, [0.0]]) + np.concatenate([[0.0], dx / 2])
    sampled = max_turn_demand(ApproachFunction.parse(text), (lo, hi), kappa,
                              n=_SAMPLED_POINTS)[0]
    outcome, report = not_run, None
    if verify:
        outcome, report = _verify(text, (lo, hi), curvature, params, margin)
    return SynthesisResult(
        status=SolverStatus.OPTIMAL,
        text=text,
        knots=knots,
        cos_delta=values,
        tan_half=t_values,
        margin=float(margin),
        kappa_max=kappa,
        domain=(lo, hi),
        objective=objective,
        exported_objective=float(weights @ exported_c),
        max_sampled_turn_demand=sampled,
        verification=outcome,
        report=report,
    )


def _verify(text: str, domain: tuple[float, float], curvature: float, params: Any,
            margin: float) -> tuple[Outcome, Any]:
    """Certified turn-demand bound of the exported text, judged against ``1 - margin``."""
    from friwalk_verify.check.verify import verify

    method = "friwalk_verify.check.verify.verify (interval-certified turn demand bound)"

    report = verify(text, domain=domain, curvature=curvature or None, params=params,
                    simulation=False, gain=False)
    bound = report.to_dict().get("turn_demand_bound")
    if bound is None or not math.isfinite(float(bound)):
        return Outcome(status=Status.INCONCLUSIVE, method=method,
                       detail=f"no finite certified bound (verdict {report.verdict})"), report
    bound = float(bound)
    target = 1.0 - margin
    if bound <= target:
        return Outcome(status=Status.PROVED, method=method, margin=target - bound,
                       detail=f"certified max |u_eq| <= {bound:.9g} <= {target:g}"), report
    return Outcome(status=Status.INCONCLUSIVE, method=method, margin=target - bound,
                   detail=f"certified bound {bound:.9g} exceeds 1 - margin = {target:g}"), report
