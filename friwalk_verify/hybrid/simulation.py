r"""Simulate the FriWalk's hybrid controllers: one trajectory or a batch (contract, issue #4).

Two verbs, :func:`simulate` and :func:`simulate_batch`, and their frozen results
:class:`Trajectory` and :class:`BatchResult`.  Units are normalised (``l_tilde``, ``theta_tilde``,
``tau = |v| t / R``; :mod:`friwalk_verify.conventions`), on a straight path.  Since ``|v| = 1`` in
these units, the normalised arc length travelled equals the normalised time: ``length == time``
by construction (both are reported because scripts rely on both keys).

Controllers (give exactly one of ``approach_angle`` and ``delta``, or both with ``handover``):

* ``approach_angle=delta0`` in ``(0, pi)``: the approach automaton
  (:mod:`friwalk_verify.hybrid.approach_automaton`), ends exactly at the origin; its guard
  rule ``approach_rule`` is ``"paper"`` (default: the paper's partition read literally) or
  ``"shortest"`` (the minimum-length extension over whole Controlled circles);
* ``delta=`` an :class:`~friwalk_verify.model.approach_function.ApproachFunction` or its text: the
  path-following law (:mod:`friwalk_verify.hybrid.path_following`);
* both, with ``handover=d_h``: the approach automaton until ``|l| <= d_h``, then the law
  (:mod:`friwalk_verify.hybrid.handover`).

Semantics (``mode``): ``"exact"`` (:mod:`friwalk_verify.hybrid.exact`: converged = entering the
ball ``max(|l|, |theta|) <= ball``, or reaching the origin for the automaton) and ``"sampled"``
(:mod:`friwalk_verify.hybrid.sampled`: zero-order hold at ``sample_rate`` Hz with
``h = |v|/(f R)``, band and switch rate).  ``params.speed < 0`` runs the walker backwards
(:mod:`friwalk_verify.hybrid.reversal`).  Every claim here is sampled evidence
(:attr:`friwalk_verify.outcomes.Status.SAMPLED`), never a proof.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, cast

import numpy as np

from friwalk_verify.model.approach_function import ApproachFunction, as_approach_function
from friwalk_verify.conventions import Action, WalkerParameters
from friwalk_verify.errors import InvalidArgument, check_finite
from friwalk_verify.hybrid.modes import Mode
from friwalk_verify.outcomes import Status, _plain

__all__ = ["Trajectory", "BatchResult", "simulate", "simulate_batch", "simulate_path",
           "DEFAULT_BALL"]

#: Radius of the convergence ball ``max(|l|, |theta|) <= ball`` (exact mode).
DEFAULT_BALL = 1e-3
_MODES = ("exact", "sampled")


@dataclass(frozen=True, kw_only=True)
class Trajectory:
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
    final : tuple (l, theta)
    band, switch_rate : sampled mode only (``None`` in exact mode).
    semantics : str
        ``"exact"`` or ``"sampled"``.
    approach_rule : str or None
        The approach automaton's guard rule (``"paper"`` or ``"shortest"``), ``None`` for the
        path-following law alone.
    status : Status
        Always :attr:`Status.SAMPLED`: a simulation is evidence, not proof.
    """

    ts: np.ndarray = field(repr=False)
    ys: np.ndarray = field(repr=False)
    segments: tuple[Action, ...]
    modes: tuple[Mode, ...]
    switch_times: np.ndarray = field(repr=False)
    converged: bool
    time: float
    length: float
    switches: int
    final: tuple[float, float]
    semantics: str
    band: tuple[float, float] | None = None
    switch_rate: float | None = None
    chattering: bool = False
    zeno: bool = False
    initial: tuple[float, float] = (0.0, 0.0)
    approach_rule: str | None = None
    status: Status = Status.SAMPLED

    def positions(self) -> np.ndarray:
        """Planar positions ``(T, 2)`` (normalised; path on the ``x`` axis, ``y = l``).

        ``x`` is the trapezoidal integral of ``cos theta`` over ``ts`` (for plots).
        """
        x = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(self.ts) * (
            np.cos(self.ys[1:, 1]) + np.cos(self.ys[:-1, 1])))])
        return np.column_stack([x, self.ys[:, 0]])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (the ``simulate --json`` object)."""
        out: dict[str, Any] = {
            "converged": bool(self.converged),
            "time": _plain(float(self.time)),
            "length": _plain(float(self.length)),
            "switches": int(self.switches),
            "segments": [a.value for a in self.segments],
            "modes": [m.value for m in self.modes],
            "final": {"l": float(self.final[0]), "theta": float(self.final[1])},
            "initial": {"l": float(self.initial[0]), "theta": float(self.initial[1])},
            "mode": self.semantics,
            "zeno": bool(self.zeno),
            "status": self.status.value,
            "approach_rule": self.approach_rule,
        }
        if self.band is not None and self.switch_rate is not None:
            out["band"] = {"l": float(self.band[0]), "theta": float(self.band[1])}
            out["switch_rate"] = float(self.switch_rate)
            out["chattering"] = bool(self.chattering)
        return out


@dataclass(frozen=True, kw_only=True)
class BatchResult:
    """A batch of runs from ``N`` initial states (arrays ``(N,)`` unless noted)."""

    n: int
    initial_states: np.ndarray = field(repr=False)
    converged: np.ndarray = field(repr=False)
    converged_fraction: float
    time: np.ndarray = field(repr=False)
    length: np.ndarray = field(repr=False)
    switches: np.ndarray = field(repr=False)
    counterexamples: np.ndarray = field(repr=False)
    final: np.ndarray = field(repr=False)
    semantics: str
    band: np.ndarray | None = field(default=None, repr=False)
    switch_rate: np.ndarray | None = field(default=None, repr=False)
    zeno: np.ndarray | None = field(default=None, repr=False)
    options: dict[str, Any] = field(default_factory=dict, repr=False)
    approach_rule: str | None = None
    status: Status = Status.SAMPLED

    def trajectory(self, index: int) -> Trajectory:
        """Re-simulate one initial state with its full trajectory (same options)."""
        l, th = (float(x) for x in self.initial_states[index])
        return simulate(l=l, theta=th, **self.options)

    def counterexample_trajectories(self, limit: int = 10) -> list[Trajectory]:
        """The trajectories of (up to ``limit``) non-converging initial states."""
        idx = np.flatnonzero(~self.converged)[:limit]
        return [self.trajectory(int(i)) for i in idx]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (the ``simulate --sample --json`` object)."""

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
            "counterexamples": [[float(a), float(b)] for a, b in self.counterexamples],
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
        return out


# ----------------------------------------------------------------------------- validation



def _controller(approach_angle: Any, delta: Any, handover: Any
                ) -> tuple[float | None, ApproachFunction | None, float | None]:
    from friwalk_verify.hybrid.approach_automaton import check_approach_angle

    if handover is not None:
        if approach_angle is None or delta is None:
            raise InvalidArgument("handover", handover,
                                  "to be used with both approach_angle and delta")
        d_h = check_finite("handover", handover)
        if d_h <= 0:
            raise InvalidArgument("handover", handover, "a positive distance (normalised)")
    elif (approach_angle is None) == (delta is None):
        raise InvalidArgument("approach_angle/delta", (approach_angle, delta),
                              "exactly one of approach_angle and delta")
    else:
        d_h = None
    angle = None if approach_angle is None else check_approach_angle(approach_angle)
    fn = None if delta is None else as_approach_function(delta)
    return angle, fn, d_h


def _rule(approach_rule: Any, angle: float | None) -> str | None:
    """The validated approach rule, or ``None`` when no approach automaton runs."""
    from friwalk_verify.hybrid.approach_automaton import RULES

    if not isinstance(approach_rule, str) or approach_rule not in RULES:
        raise InvalidArgument("approach_rule", approach_rule, "'paper' or 'shortest'")
    return approach_rule if angle is not None else None


def _options(mode: str, params: WalkerParameters | None, sample_rate: Any, ball: Any
             ) -> tuple[WalkerParameters, float, float]:
    if mode not in _MODES:
        raise InvalidArgument("mode", mode, "'exact' or 'sampled'")
    params = WalkerParameters() if params is None else params
    if not isinstance(params, WalkerParameters):
        raise InvalidArgument("params", params, "a WalkerParameters")
    rate = check_finite("sample_rate", sample_rate)
    if rate <= 0:
        raise InvalidArgument("sample_rate", sample_rate, "a positive rate in Hz")
    eps = check_finite("ball", ball)
    if not 0 < eps < 1:
        raise InvalidArgument("ball", ball, "a radius in (0, 1)")
    h = abs(params.speed) / (rate * params.turning_radius)
    return params, h, eps


def _check_states(initial_states: Any) -> np.ndarray:
    arr = np.asarray(initial_states, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] < 1:
        raise InvalidArgument("initial_states", getattr(arr, "shape", initial_states),
                              "an array of shape (N, 2) with N >= 1")
    if not np.all(np.isfinite(arr)):
        raise InvalidArgument("initial_states", "non-finite values", "finite numbers")
    return arr


# ----------------------------------------------------------------------------- engines

def _run(states: np.ndarray, angle, fn, d_h, mode, h, eps, max_time, max_events, window,
         band_limit, record, rule="paper"):
    """Forward-motion batch run; returns (engine result, hand-over time offset or None)."""
    from friwalk_verify.hybrid import exact, sampled

    if mode == "exact":
        if fn is None:
            return exact.approach_exact(states, angle, record=record, rule=rule,
                                        max_time=max_time), None
        if d_h is not None:
            from dataclasses import replace

            from friwalk_verify.hybrid.handover import handover_point

            start, t_h, used = handover_point(states, angle, d_h, rule)
            # one time limit for the whole run: the law gets what the approach left of it
            res = exact.following_exact(start, fn, ball=eps, max_time=max_time - t_h,
                                        max_events=max_events, record=record)
            late = t_h > max_time  # the limit falls inside the approach manoeuvre
            if late.any():
                cut = exact.approach_exact(states[late], angle, rule=rule, max_time=max_time)
                final = res.final.copy()
                final[late] = cut.final
                conv = res.converged & ~late
                segs = res.segments
                if segs is not None:  # the trace is the approach prefix up to max_time
                    segs = [[] if late[i] else s for i, s in enumerate(segs)]
                res = replace(res, converged=conv, time=np.where(conv, res.time, np.inf),
                              final=final, segments=segs)
                t_h = np.minimum(t_h, max_time)
            return res, (t_h, start, used)
        return exact.following_exact(states, fn, ball=eps, max_time=max_time,
                                     max_events=max_events, record=record), None
    if fn is None:
        policy = sampled.approach_policy(angle, h, rule)
    elif d_h is None:
        policy = sampled.following_policy(fn, h)
    else:
        appr = sampled.approach_policy(angle, h, rule)
        follow = sampled.following_policy(fn, h)
        state = {"handed": np.abs(states[:, 0]) <= d_h}

        def policy(l, th):
            if len(l) != len(state["handed"]):  # pragma: no cover - defensive
                raise RuntimeError("policy called with a different batch")
            state["handed"] |= np.abs(l) <= d_h
            return np.where(state["handed"], follow(l, th), appr(l, th))

    return sampled.sampled_run(states, policy, h=h, max_time=max_time, window=window,
                               band_limit=band_limit, record=record), None


def _default_max_time(mode: str, states: np.ndarray, angle: float | None = None) -> float:
    """Exact: 200; sampled: ``40 + 2 max |l0|`` (enough for the transient plus the window).

    With the approach automaton in exact mode the limit is 200 plus the automaton's length
    bound ``4 pi + (max |l0| + 4)/sin(delta)`` (turn <= 2 pi, straight to the corner, final turn
    <= 2 pi), so that the default never cuts a manoeuvre and leaves a hand-over 200.
    """
    if mode != "exact":
        return 40.0 + 2.0 * float(np.max(np.abs(states[:, 0])))
    if angle is None:
        return 200.0
    reach = float(np.max(np.abs(states[:, 0])))
    return 200.0 + 4.0 * math.pi + (reach + 4.0) / math.sin(angle)


def simulate(*, approach_angle: float | None = None, delta: ApproachFunction | str | None = None,
             l: float, theta: float, mode: str = "exact", params: WalkerParameters | None = None,
             sample_rate: float = 50.0, max_time: float | None = None, ball: float = DEFAULT_BALL,
             handover: float | None = None, max_events: int = 64, window: float = 10.0,
             band_limit: float | None = None, points_per_segment: int = 64,
             approach_rule: str = "paper") -> Trajectory:
    """Simulate one run from ``(l, theta)`` on a straight path (see the module docstring).

    Parameters
    ----------
    approach_angle : float, optional
        Constant approach angle in ``(0, pi)``: the approach automaton.
    delta : ApproachFunction or str, optional
        ``delta(l)``: the path-following law (text goes through the allow-list parser).
    l, theta : float
        Initial ``l_tilde`` and ``theta_tilde`` (rad).
    mode : {"exact", "sampled"}
        Semantics (:mod:`.hybrid.exact`, :mod:`.hybrid.sampled`).
    params : WalkerParameters, optional
        ``speed`` and ``turning_radius`` set ``h = |v|/(f R)``; ``speed < 0`` runs backwards.
    sample_rate : float
        Controller rate ``f`` in Hz (sampled mode).
    max_time : float, optional
        Normalised time limit of the whole run; a run not converged by then is reported
        not converged (default: 200 exact, plus the approach automaton's length bound when
        ``approach_angle`` is given; ``40 + 2|l|`` sampled).
    ball : float
        Convergence ball radius (exact mode), default ``1e-3``.
    handover : float, optional
        With both controllers: hand over at ``|l| <= handover`` (:mod:`.hybrid.handover`).
    max_events : int
        Exact mode: switch budget per run (exceeded = ``zeno``).
    window, band_limit : float
        Sampled mode: final window for the band, and the band that counts as converged
        (default ``8 h``).
    points_per_segment : int
        Exact mode: samples of each analytic segment in ``ts``/``ys``.
    approach_rule : {"paper", "shortest"}
        Guard rule of the approach automaton (:mod:`.hybrid.approach_automaton`): the paper's
        partition read literally (default) or the shortest Turning - Straight - Controlled plan
        over whole circles (the minimum-length extension).  Ignored without ``approach_angle``.

    Examples
    --------
    >>> tr = simulate(approach_angle=math.pi / 2, l=5.0, theta=0.0)
    >>> [a.value for a in tr.segments], round(tr.length, 9)
    (['TURN_RIGHT', 'GO_STRAIGHT', 'TURN_LEFT'], 6.141592654)
    """
    angle, fn, d_h = _controller(approach_angle, delta, handover)
    rule = _rule(approach_rule, angle)
    params, h, eps = _options(mode, params, sample_rate, ball)
    l0, th0 = check_finite("l", l), check_finite("theta", theta)
    backward = params.speed < 0
    state = np.array([[-l0 if backward else l0, th0]])
    tmax = _default_max_time(mode, state, angle) if max_time is None else check_finite("max_time",
                                                                              max_time)
    res, hand = _run(state, angle, fn, d_h, mode, h, eps, tmax, max_events, window, band_limit,
                     True, rule or "paper")
    from friwalk_verify.hybrid.trace import trace_exact, trace_sampled

    if mode == "exact":
        tr = trace_exact(res, state[0], angle, fn, d_h, hand, eps, points_per_segment, rule)
    else:
        tr = trace_sampled(res)
    ts, ys, segments, modes, starts = tr
    if backward:
        from friwalk_verify.hybrid.reversal import mirror_action, mirror_states

        ys = mirror_states(ys)
        segments = tuple(mirror_action(a) for a in segments)
    final = (float(ys[-1, 0]), float(ys[-1, 1]))
    time = float(res.time[0]) + (float(hand[0][0]) if hand is not None and mode == "exact"
                                 else 0.0)
    band = rate = None
    chattering = zeno = False
    if mode == "sampled":
        band = (float(res.band[0, 0]), float(res.band[0, 1]))
        rate = float(res.switch_rate[0])
        chattering = bool(res.chattering[0])
    else:
        zeno = bool(res.zeno[0])
    return Trajectory(ts=ts, ys=ys, segments=tuple(segments), modes=tuple(modes),
                      switch_times=np.asarray(starts[1:], dtype=float),
                      converged=bool(res.converged[0]), time=time, length=time,
                      switches=max(len(segments) - 1, 0) if mode == "exact"
                      else int(res.switches[0]),
                      final=final, semantics=mode, band=band, switch_rate=rate,
                      chattering=chattering, zeno=zeno, initial=(l0, th0),
                      approach_rule=rule)


def simulate_batch(*, approach_angle: float | None = None,
                   delta: ApproachFunction | str | None = None,
                   initial_states: np.ndarray | None = None, sample: int | None = None,
                   seed: int = 0, domain_l: tuple[float, float] = (-10.0, 10.0),
                   domain_theta: tuple[float, float] = (-math.pi, math.pi), mode: str = "exact",
                   params: WalkerParameters | None = None, sample_rate: float = 50.0,
                   max_time: float | None = None, ball: float = DEFAULT_BALL,
                   handover: float | None = None, max_events: int = 64, window: float = 10.0,
                   band_limit: float | None = None,
                   approach_rule: str = "paper") -> BatchResult:
    """Simulate ``N`` runs at once (vectorised; no Python loop per trajectory).

    Give ``initial_states`` ``(N, 2)``, or ``sample=N`` for deterministic states from
    :func:`~friwalk_verify.hybrid.batch.sample_initial_states` (grid + Sobol' with ``seed``).
    ``approach_rule`` is the approach automaton's guard rule, as in :func:`simulate`.

    Examples
    --------
    >>> b = simulate_batch(delta="pi/2*tanh(l)", sample=64, seed=0)
    >>> b.n, b.converged_fraction
    (64, 1.0)
    """
    angle, fn, d_h = _controller(approach_angle, delta, handover)
    rule = _rule(approach_rule, angle)
    params, h, eps = _options(mode, params, sample_rate, ball)
    if (initial_states is None) == (sample is None):
        raise InvalidArgument("initial_states/sample", (initial_states, sample),
                              "exactly one of initial_states and sample")
    if initial_states is None:
        from friwalk_verify.hybrid.batch import sample_initial_states

        states = sample_initial_states(cast(int, sample), seed=seed, domain_l=domain_l,
                                       domain_theta=domain_theta)
    else:
        states = _check_states(initial_states)
    backward = params.speed < 0
    run_states = states.copy()
    if backward:
        run_states[:, 0] = -run_states[:, 0]
    tmax = _default_max_time(mode, run_states, angle) if max_time is None else check_finite(
        "max_time", max_time)
    res, hand = _run(run_states, angle, fn, d_h, mode, h, eps, tmax, max_events, window,
                     band_limit, False, rule or "paper")
    time = res.time + (hand[0] if hand is not None and mode == "exact" else 0.0)
    final = res.final.copy()
    if backward:
        final[:, 0] = -final[:, 0]
    options = dict(approach_angle=approach_angle, delta=fn, mode=mode, params=params,
                   sample_rate=sample_rate, max_time=tmax, ball=eps, handover=handover,
                   max_events=max_events, window=window, band_limit=band_limit,
                   approach_rule=approach_rule)
    conv = np.asarray(res.converged, dtype=bool)
    return BatchResult(
        n=len(states), initial_states=states, converged=conv,
        converged_fraction=float(np.mean(conv)), time=time, length=time.copy(),
        switches=np.asarray(res.switches) + (hand[2] if hand is not None else 0),
        counterexamples=states[~conv], final=final,
        semantics=mode, band=getattr(res, "band", None) if mode == "sampled" else None,
        switch_rate=res.switch_rate if mode == "sampled" else None,
        zeno=getattr(res, "zeno", None), options=options, approach_rule=rule)


def simulate_path(*, delta: ApproachFunction | str, path: Any = None,
                  pose: tuple[float, float, float] | None = None,
                  params: WalkerParameters | None = None, sample_rate: float = 50.0,
                  max_time: float | None = None, window: float = 5.0,
                  band_limit: float | None = None) -> Any:
    """The walker on a curved path (Cartesian unicycle, sampled data; :mod:`.hybrid.curved`).

    Defaults: the canned :func:`~friwalk_verify.model.paths.generic_path` and the paper's start pose
    ``(1, 5, 0)``; ``max_time`` (s) long enough to reach the path's end at ``|v|`` plus 20 s.
    Returns a :class:`~friwalk_verify.hybrid.curved.PathTrajectory`.
    """
    from friwalk_verify.hybrid.curved import curved_sampled, summarise
    from friwalk_verify.model.canned import PAPER_START_POSE
    from friwalk_verify.model.paths import Path, generic_path

    fn = as_approach_function(delta)
    params, _, _ = _options("sampled", params, sample_rate, DEFAULT_BALL)
    if params.speed <= 0:
        raise InvalidArgument("params.speed", params.speed, "a forward speed (> 0) on a path")
    path = generic_path() if path is None else path
    if not isinstance(path, Path):
        raise InvalidArgument("path", path, "a friwalk_verify.model.paths.Path")
    pose = PAPER_START_POSE if pose is None else pose
    if len(pose) != 3:
        raise InvalidArgument("pose", pose, "(x, y, theta)")
    pose = (check_finite("pose", pose[0]), check_finite("pose", pose[1]),
            check_finite("pose", pose[2]))
    tmax = path.length / params.speed + 20.0 if max_time is None else check_finite(
        "max_time", max_time)
    run = curved_sampled(path, fn, np.array([pose], dtype=float), params=params,
                         sample_rate=float(sample_rate), max_time=tmax)
    return summarise(run, params, window=window, band_limit=band_limit)
