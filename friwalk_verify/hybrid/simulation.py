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
``h = |v|/(f R)``, band and switch rate).  ``switches`` counts the switching events up to
convergence in both semantics (it does not grow with ``max_time``); the sampled chattering on
the band is the ``switch_rate`` of the final window, per unit ``tau`` and per second
(``switch_rate_per_second = switch_rate |v|/R``).  ``params.speed < 0`` runs the walker backwards
(:mod:`friwalk_verify.hybrid.reversal`).  Every claim here is sampled evidence
(:attr:`friwalk_verify.outcomes.Status.SAMPLED`), never a proof.
"""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument, check_finite, check_initial_states
from friwalk_verify.hybrid.dispatch import (
    MAX_PATH_STEPS,
    check_max_time,
    check_run_options,
    controller,
    default_max_time,
    engine_options,
    rule_of,
    run_batch,
)
from friwalk_verify.hybrid.trajectory import DEFAULT_BALL, BatchResult, Trajectory
from friwalk_verify.model.approach_function import ApproachFunction, check_approach_function

__all__ = ["Trajectory", "BatchResult", "simulate", "simulate_batch", "simulate_path",
           "DEFAULT_BALL"]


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
        (default ``8 h``; for the law, given or not, cut to half the distance of the nearest
        off-path equilibrium of the sliding motion, :func:`~.sampled.path_band_limit`).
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
    angle, fn, d_h = controller(approach_angle, delta, handover)
    rule = rule_of(approach_rule, angle)
    params, h, eps = engine_options(mode, params, sample_rate, ball)
    check_run_options(max_events=max_events, window=window, band_limit=band_limit,
                      points_per_segment=points_per_segment)
    l0, th0 = check_finite("l", l), check_finite("theta", theta)
    backward = params.speed < 0
    state = np.array([[-l0 if backward else l0, th0]])
    tmax = default_max_time(mode, state, angle) if max_time is None else check_max_time(
        max_time)
    res, hand = run_batch(state, angle, fn, d_h, mode, h, eps, tmax, max_events, window, band_limit,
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
    band = rate = per_s = None
    chattering = zeno = False
    if mode == "sampled":
        band = (float(res.band[0, 0]), float(res.band[0, 1]))
        rate = float(res.switch_rate[0])
        per_s = rate * _per_second(params)
        chattering = bool(res.chattering[0])
    else:
        zeno = bool(res.zeno[0])
    return Trajectory(ts=ts, ys=ys, segments=tuple(segments), modes=tuple(modes),
                      switch_times=np.asarray(starts[1:], dtype=float),
                      converged=bool(res.converged[0]), time=time, length=time,
                      switches=max(len(segments) - 1, 0) if mode == "exact"
                      else int(res.switches[0]),
                      final=final, semantics=mode, band=band, switch_rate=rate,
                      switch_rate_per_second=per_s, chattering=chattering, zeno=zeno,
                      initial=(l0, th0),
                      approach_rule=rule, max_time=tmax)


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
    :func:`~friwalk_verify.model.sampling.sample_initial_states` (grid + Sobol' with ``seed``).
    ``approach_rule`` is the approach automaton's guard rule, as in :func:`simulate`.

    Parameters
    ----------
    approach_angle, delta
        The controllers, as in :func:`simulate`.
    initial_states : ndarray of shape (N, 2), optional
        Initial ``(l_tilde, theta_tilde)``, one row per run; give this or ``sample``.
    sample : int, optional
        Number of deterministic states (a grid plus scrambled Sobol' points).
    seed : int
        Seed of the Sobol' scrambling of ``sample`` (default 0).
    domain_l, domain_theta : (float, float)
        Ranges of ``sample``'s states (default ``(-10, 10)`` and ``(-pi, pi)``).
    mode, params, sample_rate, max_time, ball, handover, max_events, window, band_limit
        As in :func:`simulate`; the default ``max_time`` uses the largest ``|l|`` of the batch.
    approach_rule : {"paper", "shortest"}
        As in :func:`simulate` (default ``"paper"``).

    Returns
    -------
    BatchResult
        Per-run arrays (``converged``, ``time``, ``length``, ``switches``, ...) and the
        non-converging initial states as ``counterexamples`` (sampled evidence).

    Examples
    --------
    >>> b = simulate_batch(delta="pi/2*tanh(l)", sample=64, seed=0)
    >>> b.n, b.converged_fraction
    (64, 1.0)
    """
    angle, fn, d_h = controller(approach_angle, delta, handover)
    rule = rule_of(approach_rule, angle)
    params, h, eps = engine_options(mode, params, sample_rate, ball)
    check_run_options(max_events=max_events, window=window, band_limit=band_limit)
    if (initial_states is None) == (sample is None):
        raise InvalidArgument("initial_states/sample", (initial_states, sample),
                              "exactly one of initial_states and sample")
    if initial_states is None:
        from friwalk_verify.model.sampling import sample_initial_states

        states = sample_initial_states(cast(int, sample), seed=seed, domain_l=domain_l,
                                       domain_theta=domain_theta)
    else:
        states = check_initial_states(initial_states)
    backward = params.speed < 0
    run_states = states.copy()
    if backward:
        run_states[:, 0] = -run_states[:, 0]
    tmax = default_max_time(mode, run_states, angle) if max_time is None else check_max_time(
        max_time)
    res, hand = run_batch(run_states, angle, fn, d_h, mode, h, eps, tmax, max_events, window,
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
        switch_rate_per_second=(res.switch_rate * _per_second(params) if mode == "sampled"
                                else None),
        zeno=getattr(res, "zeno", None), options=options, approach_rule=rule, rerun=simulate)


def _per_second(params: WalkerParameters) -> float:
    """``|v|/R`` in 1/s: a rate per unit ``tau = |v| t/R`` times this is a rate per second."""
    return abs(params.speed) / params.turning_radius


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
    from friwalk_verify.model.paths import Path, check_pose, generic_path

    fn = check_approach_function(delta)
    params, _, _ = engine_options("sampled", params, sample_rate, DEFAULT_BALL)
    check_run_options(window=window, band_limit=band_limit)
    if params.speed <= 0:
        raise InvalidArgument("params.speed", params.speed, "a forward speed (> 0) on a path")
    path = generic_path() if path is None else path
    if not isinstance(path, Path):
        raise InvalidArgument("path", path, "a friwalk_verify.model.paths.Path")
    pose = check_pose(PAPER_START_POSE if pose is None else pose)
    tmax = path.length / params.speed + 20.0 if max_time is None else check_max_time(
        max_time)
    if not 1.0 <= tmax * float(sample_rate) <= MAX_PATH_STEPS:  # 1e9 s: a 1.09 TiB trace
        raise InvalidArgument("max_time", tmax, f"1 to {MAX_PATH_STEPS:g} controller steps: "
                              f"max_time * sample_rate in [1, {MAX_PATH_STEPS:g}] (s * Hz)")
    run = curved_sampled(path, fn, np.array([pose], dtype=float), params=params,
                         sample_rate=float(sample_rate), max_time=tmax)
    return summarise(run, params, window=window, band_limit=band_limit)
