r"""The results of a simulation: one :class:`Trajectory`, or a :class:`BatchResult` of ``N`` runs.

Frozen records in normalised units (:mod:`friwalk_verify.conventions`); both serialise to the
``simulate --json`` objects.  Every claim they carry is sampled evidence
(:attr:`friwalk_verify.outcomes.Status.SAMPLED`), never a proof.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from friwalk_verify.conventions import Action
from friwalk_verify.hybrid.modes import Mode
from friwalk_verify.outcomes import ArrayFields, Serialised, Status

__all__ = ["Trajectory", "BatchResult", "DEFAULT_BALL", "MAX_COUNTEREXAMPLES"]

#: Radius of the convergence ball ``max(|l|, |theta|) <= ball`` (exact mode).
DEFAULT_BALL = 1e-3
#: Non-converging starts listed in a batch's JSON summary (the count is always given).
MAX_COUNTEREXAMPLES = 100


@dataclass(frozen=True, kw_only=True, repr=False)
class Trajectory(Serialised, ArrayFields):
    """One simulated run (normalised units).

    Attributes
    ----------
    ts : ndarray (T,)
        Normalised times.
    ys : ndarray (T, 2)
        States ``(l_tilde, theta_tilde)``.
    segments : tuple of Action
        The manoeuvres in order (a sliding stretch is ``GO_STRAIGHT``; see ``modes``).
    modes : tuple of Mode
        The automaton state of each segment.
    switch_times : ndarray
        Start times of segments 2, 3, ...
    converged : bool
    time, length : float
        To convergence (``inf`` if not converged); equal in normalised units.
    switches : int
        Switching events up to convergence (entering the ball in exact mode, the band's
        convergence set in sampled mode; :mod:`~friwalk_verify.hybrid.sampled`), or up to the
        time limit if the run did not converge.  It does not grow with ``max_time``.
    final : tuple (l, theta)
    band : tuple (l, theta) or None
        Sampled mode: ``max |l|``, ``max |theta|`` over the final window (``None`` exact).
    switch_rate, switch_rate_per_second : float or None
        Sampled mode: the chattering on the band, switches per unit ``tau`` and per second
        (``switch_rate * |v|/R``) in the final window (``None`` in exact mode).
    semantics : str
        ``"exact"`` or ``"sampled"``.
    approach_rule : str or None
        The approach automaton's guard rule (``"paper"`` or ``"shortest"``), ``None`` for the
        path-following law alone.
    status : Status
        Always :attr:`Status.SAMPLED`: a simulation is evidence, not proof.
    max_time : float or None
        The time limit the run was given (normalised; ``None`` when not recorded): a run that
        did not converge stopped on it, on the event limit (``zeno``), or before it where the
        sliding motion ends away from the path.
    """

    ts: np.ndarray
    ys: np.ndarray
    segments: tuple[Action, ...]
    modes: tuple[Mode, ...]
    switch_times: np.ndarray
    converged: bool
    time: float
    length: float
    switches: int
    final: tuple[float, float]
    semantics: str
    band: tuple[float, float] | None = None
    switch_rate: float | None = None
    switch_rate_per_second: float | None = None
    chattering: bool = False
    zeno: bool = False
    initial: tuple[float, float] = (0.0, 0.0)
    approach_rule: str | None = None
    status: Status = Status.SAMPLED
    max_time: float | None = None

    def positions(self) -> np.ndarray:
        """Planar positions ``(T, 2)`` (normalised; path on the ``x`` axis, ``y = l``).

        ``x`` is the trapezoidal integral of ``cos theta`` over ``ts`` (for plots).
        """
        x = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(self.ts) * (
            np.cos(self.ys[1:, 1]) + np.cos(self.ys[:-1, 1])))])
        return np.column_stack([x, self.ys[:, 0]])

    @property
    def _final_json(self) -> dict[str, float]:
        return {"l": float(self.final[0]), "theta": float(self.final[1])}

    @property
    def _initial_json(self) -> dict[str, float]:
        return {"l": float(self.initial[0]), "theta": float(self.initial[1])}

    @property
    def _sampled(self) -> bool:
        """A band was measured (sampled mode): the band keys are in the JSON."""
        return self.band is not None and self.switch_rate is not None

    @property
    def _band_json(self) -> dict[str, float] | None:
        if not self._sampled:
            return None
        assert self.band is not None
        return {"l": float(self.band[0]), "theta": float(self.band[1])}

    @property
    def _switch_rate_json(self) -> float | None:
        return self.switch_rate if self._sampled else None

    @property
    def _per_second_json(self) -> float | None:
        return self.switch_rate_per_second if self._sampled else None

    @property
    def _chattering_json(self) -> bool | None:
        return self.chattering if self._sampled else None

    #: The ``simulate --json`` object; the band keys only in sampled mode.
    JSON_FIELDS = ("converged", "time", "length", "switches", "segments", "modes", "_final_json",
                   "_initial_json", "semantics", "zeno", "status", "approach_rule", "_band_json",
                   "_switch_rate_json", "_per_second_json", "_chattering_json")
    JSON_KEYS = {"_final_json": "final", "_initial_json": "initial", "semantics": "mode",
                 "_band_json": "band", "_switch_rate_json": "switch_rate",
                 "_per_second_json": "switch_rate_per_second", "_chattering_json": "chattering"}
    JSON_OPTIONAL = frozenset({"_band_json", "_switch_rate_json", "_per_second_json",
                               "_chattering_json"})


@dataclass(frozen=True, kw_only=True, repr=False)
class BatchResult(ArrayFields):
    """A batch of runs from ``N`` initial states (arrays ``(N,)`` unless noted).

    ``switches`` counts up to convergence, as in :class:`Trajectory`; ``band`` ``(N, 2)``,
    ``switch_rate`` (per unit ``tau``) and ``switch_rate_per_second`` are given in sampled
    mode only (the chattering on the band, final window).
    """

    n: int
    initial_states: np.ndarray
    converged: np.ndarray
    converged_fraction: float
    time: np.ndarray
    length: np.ndarray
    switches: np.ndarray
    counterexamples: np.ndarray
    final: np.ndarray
    semantics: str
    band: np.ndarray | None = None
    switch_rate: np.ndarray | None = None
    switch_rate_per_second: np.ndarray | None = None
    zeno: np.ndarray | None = None
    options: dict[str, Any] = field(default_factory=dict, repr=False)
    approach_rule: str | None = None
    status: Status = Status.SAMPLED
    #: The single-run verb that made the batch (``simulate``; handed in by ``simulate_batch`` so
    #: that this module does not import the simulation module that imports it).
    rerun: Callable[..., Trajectory] | None = field(default=None, repr=False, compare=False)

    def trajectory(self, index: int) -> Trajectory:
        """Re-simulate one initial state with its full trajectory (same options)."""
        assert self.rerun is not None, "a BatchResult made by simulate_batch"
        l, th = (float(x) for x in self.initial_states[index])
        return self.rerun(l=l, theta=th, **self.options)

    def counterexample_trajectories(self, limit: int = 10) -> list[Trajectory]:
        """The trajectories of (up to ``limit``) non-converging initial states."""
        idx = np.flatnonzero(~self.converged)[:limit]
        return [self.trajectory(int(i)) for i in idx]

    def to_dict(self, *, max_counterexamples: int | None = MAX_COUNTEREXAMPLES
                ) -> dict[str, Any]:
        """JSON-ready summary (the ``simulate --sample --json`` object).

        ``counterexamples`` lists at most ``max_counterexamples`` non-converging starts (all
        with ``None``); ``counterexample_count`` is their number and
        ``counterexamples_truncated`` says whether the list was cut (``simulate --out FILE``
        writes the full set).
        """

        def stats(x: np.ndarray) -> dict[str, Any]:
            ok = x[self.converged]
            if ok.size == 0:
                return {"mean": None, "max": None}
            return {"mean": float(np.mean(ok)), "max": float(np.max(ok))}

        out: dict[str, Any] = {
            "n": int(self.n),
            "converged": int(np.count_nonzero(self.converged)),
            "converged_fraction": float(self.converged_fraction),
            "time": stats(self.time),
            "length": stats(self.length),
            "switches": {"mean": float(np.mean(self.switches)),
                         "max": int(np.max(self.switches))},
            "counterexamples": [[float(a), float(b)] for a, b in
                                self.counterexamples[:max_counterexamples]],
            "counterexample_count": int(len(self.counterexamples)),
            "counterexamples_truncated": bool(max_counterexamples is not None
                                              and len(self.counterexamples)
                                              > max_counterexamples),
            "mode": self.semantics,
            "status": self.status.value,
            "approach_rule": self.approach_rule,
        }
        if self.zeno is not None:
            out["zeno"] = int(np.count_nonzero(self.zeno))
        if self.band is not None and self.switch_rate is not None:
            out["band"] = {"l": float(np.max(self.band[:, 0])),
                           "theta": float(np.max(self.band[:, 1]))}
            out["switch_rate"] = {"mean": float(np.mean(self.switch_rate)),
                                  "max": float(np.max(self.switch_rate))}
            if self.switch_rate_per_second is not None:
                per_s = self.switch_rate_per_second
                out["switch_rate_per_second"] = {"mean": float(np.mean(per_s)),
                                                 "max": float(np.max(per_s))}
        return out
