r"""One braking manoeuvre on the dynamic model versus its kinematic abstraction.

The kinematic model assumes a braked wheel is *locked* at once, so Turn Right is a circle of
radius ``R = d/2`` (``omega = -v/R``).  On the dynamic model (:mod:`.dynamics`) the braked wheel
of a walker pushed forward never stops under eq. ``Brakes`` alone: it decays to the creep speed
``tau^h / (b_max + b_w)``, eq. ``Brakes2`` never engages, and the walker turns on

.. math::

    \frac{\rho}{R} = \frac{\dot\alpha_l + \dot\alpha_r}{\dot\alpha_l - \dot\alpha_r},
    \qquad \dot\alpha_i^\ast = \frac{\tau^h_i}{b^b_i + b_w}
    \quad\Rightarrow\quad
    \frac{\rho^\ast}{R} = \frac{1+\varepsilon}{1-\varepsilon},\;
    \varepsilon = \frac{b_w}{b_{\max}+b_w}\,\frac{\tau^h_r}{\tau^h_l}

(closed form, :func:`steady_radius_ratio`), i.e. ``rho*/R - 1 = 2 b_w / b_max`` for a straight
push.  :func:`turn_response` simulates the manoeuvre from steady free walking and measures the
radius reached, the time to lock (to a tolerance) and the deviation from the ideal circle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from friwalk_verify.brakes.dynamics import BrakeModel, advance
from friwalk_verify.brakes.push import ConstantPush, NoisyPush, WalkingPush
from friwalk_verify.brakes.record import DynamicState, concatenate
from friwalk_verify.brakes.rolling import body_velocity, hub_torques
from friwalk_verify.conventions import Action, WalkerParameters, brake_command
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import ArrayFields, Serialised

__all__ = ["TurnResponse", "turn_response", "steady_radius_ratio", "required_friction_closed_form"]


def _turn_ratio(params: WalkerParameters, force: float, torque: float) -> float:
    tau = hub_torques(force, torque, params)
    if tau[0] <= 0.0 or tau[1] <= 0.0:
        raise InvalidArgument("push", (force, torque), "a push that drives both hubs forward")
    return float(tau[0] / tau[1])


def steady_radius_ratio(
    params: WalkerParameters, *, force: float, torque: float = 0.0
) -> float:
    r"""Closed-form steady ``rho/R`` of Turn Right under a constant push (module docstring).

    Examples
    --------
    >>> p = WalkerParameters()
    >>> round(steady_radius_ratio(p, force=1.0), 12)   # 1 + 2 b_w / b_max = 1 + 0.02/5
    1.004
    """
    b, bw = params.max_brake_friction, params.rolling_friction
    eps = bw / (b + bw) * _turn_ratio(params, force, torque)
    return (1.0 + eps) / (1.0 - eps)


def required_friction_closed_form(
    params: WalkerParameters, *, force: float, torque: float = 0.0, tolerance: float
) -> float:
    r"""Smallest ``b_max`` with steady ``|rho/R - 1| <= tolerance`` under a constant push.

    From ``(1+eps)/(1-eps) <= 1 + tol``: ``eps <= tol/(2+tol)``, so

    .. math:: b_{\max} \ge b_w\Bigl(\frac{\tau^h_r}{\tau^h_l}\,\frac{2+\mathrm{tol}}{\mathrm{tol}}
              - 1\Bigr).
    """
    if not (isinstance(tolerance, int | float) and 0.0 < tolerance < 1.0):
        raise InvalidArgument("tolerance", tolerance, "a number in (0, 1)")
    k = _turn_ratio(params, force, torque)
    return max(0.0, params.rolling_friction * (k * (2.0 + tolerance) / tolerance - 1.0))


@dataclass(frozen=True, kw_only=True, repr=False)
class TurnResponse(Serialised, ArrayFields):
    """A Turn Right on the dynamic model, started from steady free walking at ``t = 0``.

    Attributes
    ----------
    brake_friction : float
        ``b_max`` used (N·m·s/rad).
    push : str
        The push, described.
    tolerance : float
        Relative radius tolerance defining "locked".
    ts : ndarray, shape (T,)
        Times (s).
    radius_ratio : ndarray, shape (T,)
        Instantaneous ``rho/R = |v/omega|/R``.
    final_radius_ratio : float
        ``rho/R`` at the end.
    steady_radius_ratio : float or None
        Closed form for a constant push (second route), ``None`` for a noisy push.
    time_to_lock : float
        First time (s) from which ``|rho/R - 1| <= tolerance`` holds to the end; ``inf`` if never.
    within_tolerance : float
        Fraction of the samples after ``settle_time`` within the tolerance.
    held : bool
        Whether eq. ``Brakes2`` ever engaged (the wheel truly stopped).
    circle_deviation : float
        ``max | |p - c| - R | / R`` against the ideal circle of the kinematic Turn Right.
    speed_ratio : float
        Final walking speed over the initial one.
    """

    brake_friction: float
    push: str
    tolerance: float
    ts: np.ndarray
    radius_ratio: np.ndarray
    final_radius_ratio: float
    steady_radius_ratio: float | None
    time_to_lock: float
    within_tolerance: float
    held: bool
    circle_deviation: float
    speed_ratio: float

    @property
    def locked(self) -> bool:
        """Whether the radius settled within the tolerance."""
        return math.isfinite(self.time_to_lock)

    #: The JSON summary (a time to lock only if locked); ``to_dict(samples=True)`` adds the
    #: time series.
    JSON_FIELDS = ("brake_friction", "push", "tolerance", "final_radius_ratio",
                   "steady_radius_ratio", "time_to_lock", "within_tolerance", "held",
                   "circle_deviation", "speed_ratio")
    JSON_OPTIONS = {"samples": ("ts", "radius_ratio")}


def turn_response(
    model: BrakeModel,
    push: ConstantPush | NoisyPush | WalkingPush,
    *,
    duration: float = 2.0,
    step: float = 0.02,
    tolerance: float = 0.01,
    settle_time: float = 0.5,
) -> TurnResponse:
    """Simulate Turn Right (eq. ``BangBangBrake``) from steady free walking under ``push``.

    The walker starts at the origin heading along ``X_w`` with the wheel speeds of steady free
    rolling under the push at ``t = 0`` (``alpha_dot = tau^h / b_w``); the push is re-sampled
    every ``step`` s.
    """
    p = model.params
    if not (isinstance(duration, int | float) and duration > settle_time > 0.0):
        raise InvalidArgument("duration", duration, f"a time in s greater than {settle_time}")
    if not (isinstance(step, int | float) and 0.0 < step <= duration):
        raise InvalidArgument("step", step, "a positive time step in s")
    if not (isinstance(tolerance, int | float) and 0.0 < tolerance < 1.0):
        raise InvalidArgument("tolerance", tolerance, "a number in (0, 1)")
    if p.rolling_friction <= 0.0:
        raise InvalidArgument("params.rolling_friction", p.rolling_friction, "a positive b_w")
    f0, n0 = push.wrench(np.array(0.0))
    tau0 = hub_torques(f0, n0, p)
    if np.any(tau0 <= 0.0):
        raise InvalidArgument("push", push.describe(), "a push that drives both hubs forward")
    state = DynamicState(t=0.0, x=0.0, y=0.0, theta=0.0,
                         wheel_speeds=(float(tau0[0] / p.rolling_friction),
                                       float(tau0[1] / p.rolling_friction)))
    v0 = float(body_velocity(np.array(state.wheel_speeds), p)[0])
    command = brake_command(Action.TURN_RIGHT, p)
    n = int(round(duration / step))
    records = []
    for k in range(n):
        v_now, _ = body_velocity(np.array(state.wheel_speeds), p)
        f, torque = push.wrench_at(k * step, float(v_now))
        state, rec = advance(model, state, step, command, hub_torques(f, torque, p))
        records.append(rec)
    rec = concatenate(records)
    v, omega = rec.velocity(p)
    big_r = p.turning_radius
    with np.errstate(divide="ignore"):
        ratio = np.where(omega != 0.0, np.abs(v / np.where(omega != 0.0, omega, 1.0)) / big_r,
                         np.inf)
    ok = np.abs(ratio - 1.0) <= tolerance
    bad = np.nonzero(~ok)[0]
    if bad.size == 0:
        t_lock = 0.0
    elif bad[-1] == ok.size - 1:
        t_lock = math.inf
    else:
        t_lock = float(rec.ts[bad[-1] + 1])
    centre = np.array([0.0, -big_r])  # Turn Right from the origin heading +X_w
    dev = np.abs(np.hypot(rec.poses[:, 0] - centre[0], rec.poses[:, 1] - centre[1]) - big_r)
    steady = None
    if isinstance(push, ConstantPush):
        steady = steady_radius_ratio(p, force=push.force, torque=push.torque)
    late = rec.ts >= settle_time
    return TurnResponse(
        brake_friction=p.max_brake_friction,
        push=push.describe(),
        tolerance=float(tolerance),
        ts=rec.ts,
        radius_ratio=ratio,
        final_radius_ratio=float(ratio[-1]),
        steady_radius_ratio=steady,
        time_to_lock=t_lock,
        within_tolerance=float(np.mean(ok[late])),
        held=bool(rec.held[:, 0].any()),
        circle_deviation=float(np.max(dev) / big_r),
        speed_ratio=float(v[-1] / v0),
    )
