r"""Hybrid approach length against the optimum, over sampled states and approach angles.

For each sampled state ``(l_tilde, theta_tilde)`` and each constant approach angle ``delta``:

.. math:: \rho(\tilde l, \tilde\theta; \delta) =
    \frac{L_{\mathrm{hybrid}}(\tilde l, \tilde\theta; \delta)}{L^\star(\tilde l, \tilde\theta)}
    \;\ge\; 1,

with ``L*`` the closed-form Dubins-to-line optimum (:mod:`~friwalk_verify.optimal.dubins_line`)
and ``L_hybrid`` the approach automaton's length, from the simulator (issue #4,
:func:`friwalk_verify.hybrid.simulation.simulate`) and/or its closed form
(:mod:`~friwalk_verify.optimal.approach_length`).  When both are available they are compared
state by state.  The paper's statement (after Balluchi et al., Sec. "Generalised Hybrid
Solution") that ``delta = pi/2`` gives the minimum-length approach is checked on the sample:
``rho(., pi/2) = 1`` on every state and ``rho(., pi/2) <= rho(., delta)`` for every ``delta``.
This is **sampled evidence** (``Status.SAMPLED``), or a refutation with the counterexample.

The numerical OCP is checked against the closed form in :mod:`~friwalk_verify.optimal.ocp_check`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from friwalk_verify.errors import InvalidArgument, check_approach_angle
from friwalk_verify.optimal.approach_length import hybrid_approach_path
from friwalk_verify.optimal.dubins_line import dubins_to_line
from friwalk_verify.outcomes import ArrayFields, Outcome, Serialised, Status

__all__ = [
    "DeltaRow",
    "Comparison",
    "compare_approach",
    "example_paths",
]

#: Ratios within this of 1 count as "at the optimum" (floating-point noise of closed forms).
EQUAL_TOLERANCE = 1e-9


@dataclass(frozen=True, kw_only=True)
class DeltaRow(Serialised):
    """Statistics of ``rho`` for one approach angle over the states where it is defined."""

    delta: float
    n: int
    mean: float
    median: float
    minimum: float
    maximum: float
    at_optimum: float  # fraction of states with rho <= 1 + EQUAL_TOLERANCE

    @property
    def _n_json(self) -> float:
        """``n`` as the JSON has always written it (a float, like the other columns)."""
        return float(self.n)

    #: The JSON row (every value a float).
    JSON_FIELDS = ("delta", "_n_json", "mean", "median", "minimum", "maximum", "at_optimum")
    JSON_KEYS = {"_n_json": "n"}


@dataclass(frozen=True, kw_only=True, eq=False, repr=False)  # holds arrays: no elementwise ==
class Comparison(Serialised, ArrayFields):
    """Result of :func:`compare_approach`.

    Attributes
    ----------
    states : ndarray, shape (N, 2)
        Sampled ``(l_tilde, theta_tilde)``.
    deltas : ndarray, shape (D,)
        Approach angles (rad).
    optimal_length : ndarray, shape (N,)
        Closed-form optimum ``L*``.
    hybrid_length : ndarray, shape (D, N)
        Hybrid length used for the ratio (simulator if run, else closed form); NaN where the
        hybrid route did not give one (outside the closed form's region, or not converged).
    closed_form_length : ndarray, shape (D, N)
        The closed-form hybrid length (NaN outside its region).
    simulated_length : ndarray or None, shape (D, N)
        The simulator's length, if it was run.
    hybrid_source : str
        ``"simulate"`` or ``"closed-form"``.
    rows : tuple of DeltaRow
        One row per ``delta``.
    balluchi : Outcome
        The check that ``delta = pi/2`` is the minimum-length approach on the sample.
    routes : Outcome
        Agreement of the simulator and the closed form (``NOT_RUN`` without the simulator).
    """

    states: np.ndarray
    deltas: np.ndarray
    optimal_length: np.ndarray
    hybrid_length: np.ndarray
    closed_form_length: np.ndarray
    simulated_length: np.ndarray | None
    hybrid_source: str
    rows: tuple[DeltaRow, ...]
    balluchi: Outcome
    routes: Outcome
    seed: int | None = None

    @property
    def ratio(self) -> np.ndarray:
        """``rho = L_hybrid / L*``, shape ``(D, N)``."""
        return self.hybrid_length / self.optimal_length[None, :]

    def table(self) -> str:
        """A Markdown table of the per-delta statistics."""
        lines = [
            "| delta (deg) | states | mean ratio | median | min | max | at optimum |",
            "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |",
        ]
        for r in self.rows:
            lines.append(
                f"| {math.degrees(r.delta):.1f} | {r.n} | {r.mean:.4f} | {r.median:.4f} | "
                f"{r.minimum:.4f} | {r.maximum:.4f} | {100 * r.at_optimum:.1f}% |"
            )
        return "\n".join(lines)

    @property
    def n_states(self) -> int:
        """Number of states compared."""
        return int(self.states.shape[0])

    #: The JSON object (deterministic for a given seed; no arrays).
    JSON_FIELDS = ("n_states", "seed", "hybrid_source", "rows", "balluchi", "routes")


def _simulated_lengths(states: np.ndarray, delta: float) -> np.ndarray:
    """Hybrid lengths from the simulator (issue #4, exact semantics); NaN if not converged.

    The simulator's ``approach_rule="paper"`` is the paper's partition, the rule the closed form
    :func:`~friwalk_verify.optimal.approach_length.hybrid_approach_path` reads.
    """
    from friwalk_verify.hybrid.simulation import simulate_batch

    batch = simulate_batch(approach_angle=delta, initial_states=states, mode="exact",
                           approach_rule="paper")
    return np.where(np.asarray(batch.converged, dtype=bool), np.asarray(batch.length), np.nan)


def _rows(deltas: np.ndarray, ratio: np.ndarray) -> tuple[DeltaRow, ...]:
    rows = []
    for d, r in zip(deltas, ratio, strict=False):
        r = r[np.isfinite(r)]
        if r.size == 0:
            rows.append(DeltaRow(delta=float(d), n=0, mean=math.nan, median=math.nan,
                                 minimum=math.nan, maximum=math.nan, at_optimum=math.nan))
            continue
        rows.append(
            DeltaRow(
                delta=float(d),
                n=int(r.size),
                mean=float(r.mean()),
                median=float(np.median(r)),
                minimum=float(r.min()),
                maximum=float(r.max()),
                at_optimum=float(np.mean(r <= 1.0 + EQUAL_TOLERANCE)),
            )
        )
    return tuple(rows)


def _balluchi(states: np.ndarray, deltas: np.ndarray, hybrid: np.ndarray, opt: np.ndarray,
              source: str) -> Outcome:
    half = np.flatnonzero(np.isclose(deltas, math.pi / 2, rtol=0.0, atol=1e-12))
    method = f"sampled states, hybrid length ({source}) vs closed-form Dubins-to-line optimum"
    if half.size == 0:
        return Outcome(status=Status.NOT_RUN, method=method, detail="pi/2 not among the deltas")
    h = hybrid[half[0]]
    ok = np.isfinite(h)
    ratio = h / opt
    excess = np.where(ok, ratio - 1.0, -np.inf)
    worst = int(np.argmax(excess))
    if ok.any() and excess[worst] > EQUAL_TOLERANCE:
        l, th = states[worst]
        return Outcome(
            status=Status.REFUTED,
            method=method,
            margin=-float(excess[worst]),
            counterexample={"l": float(l), "theta": float(th), "hybrid_length": float(h[worst]),
                            "optimal_length": float(opt[worst])},
            detail="delta = pi/2 is longer than the optimum at this state",
        )
    # pi/2 no longer than any other delta in the set, state by state
    others = np.where(np.isfinite(hybrid), hybrid, np.inf)
    beaten = (others < h[None, :] - EQUAL_TOLERANCE * opt[None, :]) & ok[None, :]
    if beaten.any():
        k, i = np.argwhere(beaten)[0]
        return Outcome(
            status=Status.REFUTED,
            method=method,
            counterexample={"l": float(states[i, 0]), "theta": float(states[i, 1]),
                            "delta": float(deltas[k]), "length": float(hybrid[k, i]),
                            "length_pi_2": float(h[i])},
            detail="another delta is shorter than pi/2 at this state",
        )
    return Outcome(
        status=Status.SAMPLED,
        method=method,
        margin=float(-np.max(excess[ok])) if ok.any() else None,
        detail=f"hybrid(pi/2) equals the optimum (within {EQUAL_TOLERANCE:g} relative) on "
        f"{int(ok.sum())} of {ok.size} sampled states and is no longer than any other delta; "
        f"{int((~ok).sum())} states had no hybrid length",
    )


def _routes(closed: np.ndarray, simulated: np.ndarray | None, states: np.ndarray,
            deltas: np.ndarray, tolerance: float, why: str = "") -> Outcome:
    method = "simulate(mode='exact') vs closed-form Turning-Straight-Controlled length"
    if simulated is None:
        return Outcome(status=Status.NOT_RUN, method=method, detail=why)
    # one route gives a length where the other gives none (simulator not converged, or no
    # closed form): a disagreement, never skipped
    lonely = np.argwhere(np.isfinite(closed) != np.isfinite(simulated))
    if lonely.size:
        k, i = lonely[0]
        return Outcome(
            status=Status.REFUTED,
            method=method,
            counterexample={"l": float(states[i, 0]), "theta": float(states[i, 1]),
                            "delta": float(deltas[k]), "closed_form": float(closed[k, i]),
                            "simulated": float(simulated[k, i])},
            detail=f"{len(lonely)} (state, delta) pairs have a length by one route only",
        )
    both = np.isfinite(closed) & np.isfinite(simulated)
    diff = np.where(both, np.abs(closed - simulated), -np.inf)
    k, i = np.unravel_index(int(np.argmax(diff)), diff.shape)
    if both.any() and diff[k, i] > tolerance:
        return Outcome(
            status=Status.REFUTED,
            method=method,
            margin=-float(diff[k, i]),
            counterexample={"l": float(states[i, 0]), "theta": float(states[i, 1]),
                            "delta": float(deltas[k]), "closed_form": float(closed[k, i]),
                            "simulated": float(simulated[k, i])},
            detail=f"the two routes disagree by more than {tolerance:g}",
        )
    return Outcome(
        status=Status.SAMPLED,
        method=method,
        margin=float(tolerance - diff[k, i]) if both.any() else None,
        detail=f"{int(both.sum())} (state, delta) pairs agree within {tolerance:g}",
    )


def compare_approach(
    states: np.ndarray,
    deltas: Sequence[float],
    *,
    hybrid: str = "auto",
    route_tolerance: float = 1e-6,
    seed: int | None = None,
) -> Comparison:
    """Compare the hybrid approach with the optimum on ``states`` for each ``delta``.

    Parameters
    ----------
    states : ndarray, shape (N, 2)
        Initial ``(l_tilde, theta_tilde)``, ``l != 0``.
    deltas : sequence of float
        Constant approach angles in ``(0, pi)`` rad.
    hybrid : {"auto", "simulate", "closed-form"}
        Source of the hybrid length; ``"auto"`` (the same as ``"simulate"``) uses the simulator
        and compares it with the closed form; ``"closed-form"`` skips the simulator.
    route_tolerance : float
        Largest accepted difference between simulator and closed form (normalised length).
    seed : int, optional
        Recorded in the result (the seed that produced ``states``).
    """
    states = np.asarray(states, dtype=float)
    if states.ndim != 2 or states.shape[1] != 2 or states.shape[0] < 1:
        raise InvalidArgument("states", states.shape, "an array of shape (N, 2)")
    if np.any(states[:, 0] == 0.0) or not np.all(np.isfinite(states)):
        raise InvalidArgument("states", "l == 0 or non-finite", "finite states with l != 0")
    opt = np.array([dubins_to_line(l, th).length for l, th in states])  # |l| <= 1000 first
    reach = float(np.max(np.abs(states[:, 0])))
    deltas_arr = np.array([check_approach_angle(float(d), name="delta", reach=reach)
                           for d in deltas])
    if deltas_arr.size == 0:
        raise InvalidArgument("deltas", list(deltas), "at least one approach angle")
    if hybrid not in ("auto", "simulate", "closed-form"):
        raise InvalidArgument("hybrid", hybrid, '"auto", "simulate" or "closed-form"')
    use_sim = hybrid != "closed-form"

    closed = np.full((deltas_arr.size, states.shape[0]), np.nan)
    for k, d in enumerate(deltas_arr):
        for i, (l, th) in enumerate(states):
            path = hybrid_approach_path(l, th, d)
            if path is not None:
                closed[k, i] = path.length
    simulated = np.stack([_simulated_lengths(states, d) for d in deltas_arr]) if use_sim else None
    used = simulated if simulated is not None else closed
    source = "simulate" if simulated is not None else "closed-form"
    ratio = used / opt[None, :]
    why = "simulator not requested (hybrid='closed-form')"
    return Comparison(
        states=states,
        deltas=deltas_arr,
        optimal_length=opt,
        hybrid_length=used,
        closed_form_length=closed,
        simulated_length=simulated,
        hybrid_source=source,
        rows=_rows(deltas_arr, ratio),
        balluchi=_balluchi(states, deltas_arr, used, opt, source),
        routes=_routes(closed, simulated, states, deltas_arr, route_tolerance, why=why),
        seed=seed,
    )


def example_paths(l: float, theta: float, deltas: Sequence[float]) -> dict[str, Any]:
    """The optimal path and the hybrid approach for each ``delta`` from one state ``(l, theta)``.

    Keys: ``"optimal"`` (:func:`~friwalk_verify.optimal.dubins_line.dubins_to_line`) and
    ``"hybrid <delta in degrees> deg"``
    (:func:`~friwalk_verify.optimal.approach_length.hybrid_approach_path`; left out where the
    closed form gives no manoeuvre), in the order of ``deltas``.
    """
    paths: dict[str, Any] = {"optimal": dubins_to_line(l, theta)}
    for d in deltas:
        hybrid = hybrid_approach_path(l, theta, d)
        if hybrid is not None:
            paths[f"hybrid {math.degrees(d):.0f} deg"] = hybrid
    return paths
