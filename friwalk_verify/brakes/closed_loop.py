r"""The sampled bang-bang controller driving the dynamic model, against the kinematic abstraction.

The controller is the toolkit's sampled path-following law in its quantised realisation
(:func:`friwalk_verify.hybrid.sampled.following_policy` with ``realisation="quantised"``: the
paper's Turning / Go Straight alternation on the manifold, designed for the nominal hold
``h = v T_s / R``; the plain zero-order hold chatters between the two turns and keeps one
brake locked at every sample): every ``T_s = 1/sample_rate`` s it reads
``(l_tilde, theta_tilde)`` of the walker with respect to a straight path (the ``X_w`` axis:
``l = y``, ``theta_tilde = theta``) and commands an action, which eq. ``BangBangBrake`` turns
into brake coefficients (:func:`~friwalk_verify.conventions.brake_command`) for the dynamic model of
:mod:`~friwalk_verify.brakes.dynamics`.  The user pushes (:mod:`~friwalk_verify.brakes.push`).

The reference is the same law on the kinematic model
(:func:`friwalk_verify.hybrid.sampled.sampled_run`), where ``|v|`` is constant and a braked
wheel is locked at once.  Both runs are compared at equal **travelled distance** (normalised,
``sigma = int |v| dt / R``, which is the kinematic model's ``tau``): the tracking error is
``max |l_dyn(sigma) - l_kin(sigma)|`` and the same for ``theta_tilde``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from friwalk_verify.brakes.dynamics import BrakeModel, advance
from friwalk_verify.brakes.push import ConstantPush, NoisyPush, WalkingPush
from friwalk_verify.brakes.record import DynamicState
from friwalk_verify.brakes.rolling import body_velocity, hub_torques
from friwalk_verify.conventions import TURN_DEMAND, brake_command, normalise_step, wrap_angle
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction, check_approach_function
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["TrackingComparison", "closed_loop_comparison"]

_ACTION = {u: a for a, u in TURN_DEMAND.items()}


@dataclass(frozen=True, kw_only=True, repr=False)
class TrackingComparison(Serialised, ArrayFields):
    """The dynamic closed loop versus the kinematic one, at equal travelled distance.

    Attributes
    ----------
    brake_friction : float
        ``b_max`` (N·m·s/rad).
    push : str
        The user's push, described.
    delta : str
        The approach function.
    start : (float, float)
        Initial ``(l_tilde, theta_tilde)``.
    sample_rate : float
        Controller rate, Hz.
    sigma : ndarray, shape (K,)
        Travelled normalised distance at the dynamic model's samples.
    dynamic, kinematic : ndarray, shape (K, 2)
        ``(l_tilde, theta_tilde)`` of both runs at ``sigma``.
    max_l_error, max_theta_error : float
        Largest differences (``theta`` wrapped).
    final_band_dynamic, final_band_kinematic : float
        ``max(|l|, |theta|)`` over the last ``window`` of travelled distance.
    mean_speed : float
        Travelled distance over time of the dynamic run, m/s (the kinematic model's is ``v``).
    """

    brake_friction: float
    push: str
    delta: str
    start: tuple[float, float]
    sample_rate: float
    sigma: np.ndarray
    dynamic: np.ndarray
    kinematic: np.ndarray
    max_l_error: float
    max_theta_error: float
    final_band_dynamic: float
    final_band_kinematic: float
    mean_speed: float

    #: The JSON summary; ``to_dict(samples=True)`` adds both trajectories.
    JSON_FIELDS = ("brake_friction", "push", "delta", "start", "sample_rate", "max_l_error",
                   "max_theta_error", "final_band_dynamic", "final_band_kinematic", "mean_speed")
    JSON_OPTIONS = {"samples": ("sigma", "dynamic", "kinematic")}


def closed_loop_comparison(
    model: BrakeModel,
    push: ConstantPush | NoisyPush | WalkingPush,
    *,
    delta: ApproachFunction | str | None = None,
    start: tuple[float, float] = (3.0, 0.0),
    sample_rate: float = 50.0,
    length: float = 25.0,
    window: float = 5.0,
    adapt_hold: bool = False,
) -> TrackingComparison:
    """Run the sampled law on the dynamic and the kinematic model from ``start`` (module docs).

    Parameters
    ----------
    model : BrakeModel
    push : ConstantPush or NoisyPush
        Must drive both hubs forward at ``t = 0``; the walker starts at steady free walking.
    delta : ApproachFunction or str, optional
        Defaults to the paper's ``pi/2 tanh(l)``.
    start : (float, float)
        ``(l_tilde, theta_tilde)``.
    sample_rate : float
        Hz.
    length : float
        Normalised distance to travel.
    window : float
        Final stretch (normalised distance) over which the band is measured.
    adapt_hold : bool
        If true the law uses the hold of the *measured* speed, ``h = |v| T_s / R`` at each
        sample (the FriWalk's encoders give ``v``), instead of the nominal one; this separates
        the brake's lag from the speed mismatch.
    """
    from friwalk_verify.hybrid.sampled import following_policy, sampled_run
    from friwalk_verify.model.canned import paper_delta

    p = model.params
    fn = paper_delta() if delta is None else check_approach_function(delta)
    if not (isinstance(sample_rate, int | float) and sample_rate > 0.0):
        raise InvalidArgument("sample_rate", sample_rate, "a positive rate in Hz")
    if not (isinstance(length, int | float) and length > window > 0.0):
        raise InvalidArgument("length", length, f"a normalised distance above {window}")
    if p.rolling_friction <= 0.0 or p.speed <= 0.0:
        raise InvalidArgument("params", p, "positive rolling_friction and speed")
    big_r = p.turning_radius
    period = 1.0 / sample_rate
    h = normalise_step(sample_rate, p)
    policy = following_policy(fn, h, realisation="quantised")
    f0, n0 = push.wrench(np.array(0.0))
    tau0 = hub_torques(f0, n0, p)
    if np.any(tau0 <= 0.0):
        raise InvalidArgument("push", push.describe(), "a push that drives both hubs forward")
    state = DynamicState(t=0.0, x=0.0, y=float(start[0]) * big_r,
                         theta=float(wrap_angle(start[1])),
                         wheel_speeds=(float(tau0[0] / p.rolling_friction),
                                       float(tau0[1] / p.rolling_friction)))
    sigma, ys = [0.0], [(state.y / big_r, state.theta)]
    travelled = 0.0
    max_steps = int(math.ceil(20.0 * length / h))  # a stalled walker cannot hang the loop
    for _ in range(max_steps):
        if travelled >= length:
            break
        v_now, _ = body_velocity(np.array(state.wheel_speeds), p)
        law = (following_policy(fn, max(abs(float(v_now)), 1e-3 * p.speed) * period / big_r,
                                realisation="quantised") if adapt_hold else policy)
        u = int(law(np.array([state.y / big_r]), np.array([wrap_angle(state.theta)]))[0])
        f, torque = push.wrench_at(state.t, float(v_now))
        state, _ = advance(model, state, period, brake_command(_ACTION[u], p),
                           hub_torques(f, torque, p))
        travelled = state.distance / big_r
        sigma.append(travelled)
        ys.append((state.y / big_r, float(wrap_angle(state.theta))))
    sig = np.array(sigma)
    dyn = np.array(ys)
    kin_run = sampled_run(np.array([start], dtype=float), policy, h=h,
                          max_time=float(sig[-1]) + h, window=window, record=True)
    assert kin_run.ts is not None and kin_run.ys is not None  # record=True
    kin_l = np.interp(sig, kin_run.ts, kin_run.ys[0, :, 0])
    kin_th = np.interp(sig, kin_run.ts, np.unwrap(kin_run.ys[0, :, 1]))
    kin = np.column_stack([kin_l, wrap_angle(kin_th)])
    late = sig >= sig[-1] - window
    return TrackingComparison(
        brake_friction=p.max_brake_friction,
        push=push.describe(),
        delta=fn.text,
        start=(float(start[0]), float(start[1])),
        sample_rate=float(sample_rate),
        sigma=sig,
        dynamic=dyn,
        kinematic=kin,
        max_l_error=float(np.max(np.abs(dyn[:, 0] - kin[:, 0]))),
        max_theta_error=float(np.max(np.abs(wrap_angle(dyn[:, 1] - kin[:, 1])))),
        final_band_dynamic=float(np.max(np.abs(dyn[late]))),
        final_band_kinematic=float(np.max(np.abs(kin[late]))),
        mean_speed=float(state.distance / state.t) if state.t > 0 else 0.0,
    )
