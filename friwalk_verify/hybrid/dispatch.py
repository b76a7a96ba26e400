r"""Validate a simulation request and hand it to the right engine (exact or sampled semantics).

The front of :mod:`friwalk_verify.hybrid.simulation`: which controller (approach automaton,
path-following law, or both with a hand-over), which semantics (:mod:`.exact`, :mod:`.sampled`),
the sampling step ``h = |v|/(f R)`` and the default time limits.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from friwalk_verify.conventions import WalkerParameters, normalise_step
from friwalk_verify.errors import InvalidArgument, check_approach_angle, check_finite
from friwalk_verify.model.approach_function import ApproachFunction, check_approach_function

__all__ = [
    "check_max_time", "check_run_options", "controller", "default_max_time", "engine_options",
    "rule_of", "run_batch",
]

_MODES = ("exact", "sampled")

#: Size limits of a simulation request (issue 12: every size the user controls is bounded, and
#: the message states the limit).  |l| in units of R, theta in rad, time normalised (v t / R).
MAX_ABS_L = 1e3
MAX_ABS_THETA = 1e3
MAX_SAMPLE_RATE = 1e3
MAX_SAMPLED_STEPS = 10_000_000
MAX_STATES = 1_000_000
#: Controller steps of a run on a curved path (``simulate_path``: a Python loop, 64 bytes of
#: trace per step).
MAX_PATH_STEPS = 1_000_000
#: Exact mode: switch budget per run, samples per segment of a traced run, and their product.
MAX_EVENTS = 100_000
MAX_POINTS_PER_SEGMENT = 10_000
MAX_TRACE_POINTS = 10_000_000


def _check_limits(states: np.ndarray, max_time: float, mode: str, h: float,
                  angle: float | None = None) -> None:
    """Refuse requests whose cost is unbounded (tables grow with |l|, steps with the time) or
    that double precision cannot trace (an approach angle so close to 0 or pi that the
    straight leg is longer than :data:`~friwalk_verify.errors.MAX_APPROACH_LEG`)."""
    if len(states) > MAX_STATES:
        raise InvalidArgument("initial_states", len(states), f"at most {MAX_STATES} states")
    worst_l = float(np.max(np.abs(states[:, 0])))
    if worst_l > MAX_ABS_L:
        raise InvalidArgument("l", worst_l, f"|l| <= {MAX_ABS_L:g} (normalised l/R)")
    worst_theta = float(np.max(np.abs(states[:, 1])))
    if worst_theta > MAX_ABS_THETA:
        raise InvalidArgument("theta", worst_theta, f"|theta| <= {MAX_ABS_THETA:g} rad")
    if angle is not None:
        check_approach_angle(angle, reach=worst_l)
    if not max_time > 0:
        raise InvalidArgument("max_time", max_time, "a positive time (normalised)")
    if mode == "sampled" and max_time < h:  # no controller step: "converged" at tau = 0
        raise InvalidArgument("h", h, f"a controller step h = |v|/(f R) (normalised) of at "
                              f"most max_time = {max_time:.6g}, one step at least: a higher "
                              "sample_rate")
    if mode == "sampled" and max_time / h > MAX_SAMPLED_STEPS:  # one controller step per h
        raise InvalidArgument("max_time", max_time, f"at most {MAX_SAMPLED_STEPS:g} controller "
                              f"steps in sampled mode: max_time <= {MAX_SAMPLED_STEPS * h:g} "
                              "at this rate and speed")


def _check_delta_at_starts(fn: ApproachFunction, states: np.ndarray) -> None:
    """Refuse starts where ``delta(l)`` is not a finite real number: the law
    ``u = -sign(theta + delta(l))`` is undefined there, and a run of NaN states would be
    reported as a run that did not converge.  Evaluated by the engines' own closures
    (:func:`~friwalk_verify.hybrid.fast_delta.compiled`, cached): the check costs about 1% of a
    batch, where the tree walk cost 7%."""
    from friwalk_verify.hybrid.fast_delta import compiled

    with np.errstate(all="ignore"):
        values = np.broadcast_to(np.asarray(compiled(fn).value(states[:, 0]), dtype=float),
                                 states[:, 0].shape)
    bad = ~np.isfinite(values)
    if bad.any():
        where = float(states[int(np.argmax(bad)), 0])
        count = "" if len(states) == 1 else f", at {int(bad.sum())} of {len(states)} starts"
        raise InvalidArgument("l", where, f"a start where delta is a finite real number; "
                              f"delta({where:g}) is not{count}")


def controller(approach_angle: Any, delta: Any, handover: Any
               ) -> tuple[float | None, ApproachFunction | None, float | None]:
    """The validated ``(approach angle, approach function, hand-over distance)`` of a run."""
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
    fn = None if delta is None else check_approach_function(delta)
    return angle, fn, d_h


def rule_of(approach_rule: Any, angle: float | None) -> str | None:
    """The validated approach rule, or ``None`` when no approach automaton runs."""
    from friwalk_verify.hybrid.approach_automaton import RULES

    if not isinstance(approach_rule, str) or approach_rule not in RULES:
        raise InvalidArgument("approach_rule", approach_rule, "'paper' or 'shortest'")
    return approach_rule if angle is not None else None


def engine_options(mode: str, params: WalkerParameters | None, sample_rate: Any, ball: Any
                   ) -> tuple[WalkerParameters, float, float]:
    """The validated ``(params, normalised step h, ball radius)`` of a run."""
    if mode not in _MODES:
        raise InvalidArgument("mode", mode, "'exact' or 'sampled'")
    params = WalkerParameters() if params is None else params
    if not isinstance(params, WalkerParameters):
        raise InvalidArgument("params", params, "a WalkerParameters")
    rate = check_finite("sample_rate", sample_rate)
    if not 0 < rate <= MAX_SAMPLE_RATE:
        raise InvalidArgument("sample_rate", sample_rate,
                              f"a positive rate in Hz, at most {MAX_SAMPLE_RATE:g}")
    eps = check_finite("ball", ball)
    if not 0 < eps < 1:
        raise InvalidArgument("ball", ball, "a radius in (0, 1)")
    h = normalise_step(rate, params)
    return params, h, eps


# ----------------------------------------------------------------------------- engines

def run_batch(states: np.ndarray, angle, fn, d_h, mode, h, eps, max_time, max_events, window,
              band_limit, record, rule="paper"):
    """Forward-motion batch run; returns (engine result, hand-over time offset or None)."""
    from friwalk_verify.hybrid import exact, sampled

    _check_limits(states, max_time, mode, h, angle)
    if fn is not None and d_h is None:  # (with a hand-over, the approach angle acts first)
        _check_delta_at_starts(fn, states)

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
    if fn is not None:  # the band is tied to the path: no off-path equilibrium inside it
        limit = sampled.BAND_LIMIT_FACTOR * h if band_limit is None else float(band_limit)
        band_limit = sampled.path_band_limit(fn, limit, ball=eps)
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


#: ``max_events`` or ``points_per_segment`` of :func:`check_run_options` not given.
_ABSENT: Any = object()


def check_run_options(*, window: Any, band_limit: Any, max_events: Any = _ABSENT,
                      points_per_segment: Any = _ABSENT) -> None:
    """Refuse engine options out of range: ``window`` a positive finite time, ``band_limit``
    ``None`` or a positive finite bound, ``max_events`` (when given) an integer in
    ``[1, MAX_EVENTS]``, ``points_per_segment`` (a traced run, when given) an integer in
    ``[2, MAX_POINTS_PER_SEGMENT]`` with ``(max_events + 1) * points_per_segment <=
    MAX_TRACE_POINTS``."""
    from friwalk_verify.errors import check_integer, check_real

    for name, value in (("window", window), ("band_limit", band_limit)):
        if value is not None or name == "window":
            check_real(name, value, low=0.0, open_low=True,
                       expected="a positive finite number (normalised)")
    events = 0 if max_events is _ABSENT else check_integer("max_events", max_events, 1,
                                                           MAX_EVENTS)
    if points_per_segment is not _ABSENT:
        points = check_integer("points_per_segment", points_per_segment, 2,
                               MAX_POINTS_PER_SEGMENT)
        if (events + 1) * points > MAX_TRACE_POINTS:
            raise InvalidArgument("points_per_segment", points, f"(max_events + 1) * "
                                  f"points_per_segment <= {MAX_TRACE_POINTS:g}")


def check_max_time(max_time: Any) -> float:
    """A positive, finite time limit (normalised τ; seconds for ``simulate_path``)."""
    value = check_finite("max_time", max_time)
    if value <= 0:
        raise InvalidArgument("max_time", max_time, "a positive time limit")
    return value


def default_max_time(mode: str, states: np.ndarray, angle: float | None = None) -> float:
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
