r"""When does the brake make the walker turn at radius ``R``?  The abstraction study.

For a grid of ``b_max`` and a set of user pushes (straight, steering against the turn, noisy)
:func:`abstraction_study` runs :func:`~friwalk_verify.brakes.manoeuvre.turn_response` and
reports the radius reached, the time to lock and the deviation from the ideal circle, then the
``b_max`` needed for the kinematic abstraction to hold within the tolerance:

* by the **closed form** of the steady radius (constant pushes only;
  :func:`~friwalk_verify.brakes.manoeuvre.required_friction_closed_form`), and
* by **simulation**: bisection in ``log b_max`` on "every push locks within ``tolerance`` before
  ``max_lock_time`` and stays locked", which adds the transient the closed form ignores (and,
  over a turn of ``duration`` s, the slow wheel mode ``M_ll / b_w ~ 5 s`` that has not settled).

The closed loop (:mod:`~friwalk_verify.brakes.closed_loop`): for each ``b_max`` the sampled
law drives the dynamic walker pushed by a walking user, and the tracking error against the
kinematic closed loop at equal travelled distance is reported; the smallest grid ``b_max``
whose error is within ``tracking_tolerance`` (normalised ``l``) is the closed-loop requirement.

Both are sampled evidence about this model with these (assumed) parameters, not proofs.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from friwalk_verify.brakes.closed_loop import TrackingComparison, closed_loop_comparison
from friwalk_verify.brakes.dynamics import BrakeModel
from friwalk_verify.brakes.manoeuvre import (
    TurnResponse,
    required_friction_closed_form,
    turn_response,
)
from friwalk_verify.brakes.push import ConstantPush, NoisyPush, WalkingPush, walking_force
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument, check_integer
from friwalk_verify.outcomes import Status

__all__ = ["StudyRow", "AbstractionStudy", "default_pushes", "abstraction_study"]


def default_pushes(
    params: WalkerParameters, *, seed: int = 0
) -> tuple[ConstantPush | NoisyPush, ...]:
    """The study's pushes, in units of the walking force ``F_0`` (:func:`walking_force`).

    Straight pushes ``F_0/2``, ``F_0``, ``2 F_0``; ``F_0`` while steering against Turn Right
    with ``N = F_0 d / 8`` (so ``tau^h_r / tau^h_l = 5/3``); and a noisy push
    (``F_0 +- 0.2 F_0``, ``N = 0 +- F_0 d / 20``, OU with correlation time 0.5 s).
    """
    f0 = walking_force(params)
    d = params.axle_length
    return (
        ConstantPush(force=0.5 * f0),
        ConstantPush(force=f0),
        ConstantPush(force=2.0 * f0),
        ConstantPush(force=f0, torque=f0 * d / 8.0),
        NoisyPush(force=f0, force_std=0.2 * f0, torque_std=f0 * d / 20.0, seed=seed),
    )


@dataclass(frozen=True, kw_only=True)
class StudyRow:
    """One ``(b_max, push)`` cell of the study (a :class:`TurnResponse` summary)."""

    brake_friction: float
    response: TurnResponse

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return self.response.to_dict()


@dataclass(frozen=True, kw_only=True)
class AbstractionStudy:
    """How far the dynamic walker departs from the kinematic abstraction (Turn Right).

    Attributes
    ----------
    params : WalkerParameters
        Parameters (``max_brake_friction`` is overridden by each grid value).
    tolerance : float
        Relative radius tolerance ``|rho/R - 1|``.
    max_lock_time : float
        Longest accepted time to lock (s).
    pushes : tuple of str
        The pushes, described.
    rows : tuple of StudyRow
        Every grid cell.
    required_closed_form : float
        ``b_max`` for the steady radius within tolerance, all constant pushes (closed form).
    required_simulated : float or None
        ``b_max`` for lock within ``max_lock_time`` and staying locked, all pushes
        (bisection); ``None`` if not bracketed by ``search_range``.
    status : Status
        ``SAMPLED``: evidence from simulating this model.
    """

    params: WalkerParameters
    tolerance: float
    max_lock_time: float
    pushes: tuple[str, ...]
    rows: tuple[StudyRow, ...]
    required_closed_form: float
    required_simulated: float | None
    search_range: tuple[float, float]
    tracking: tuple[TrackingComparison, ...] = ()
    tracking_tolerance: float = 0.05
    status: Status = Status.SAMPLED
    detail: str = field(default="")

    @property
    def required_tracking(self) -> float | None:
        """Smallest grid ``b_max`` from which every closed-loop tracking error (l) is within
        ``tracking_tolerance``; ``None`` if none is."""
        ok: dict[float, bool] = {}
        for t in self.tracking:
            ok[t.brake_friction] = ok.get(t.brake_friction, True) and (
                t.max_l_error <= self.tracking_tolerance)
        good = sorted(b for b in ok if all(ok[c] for c in ok if c >= b))
        return good[0] if good else None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (the machine truth the CLI prints)."""
        return {
            "status": self.status.value,
            "detail": self.detail,
            "params": self.params.to_dict(),
            "tolerance": self.tolerance,
            "max_lock_time": self.max_lock_time,
            "pushes": list(self.pushes),
            "rows": [r.to_dict() for r in self.rows],
            "tracking_tolerance": self.tracking_tolerance,
            "tracking": [t.to_dict() for t in self.tracking],
            "required_brake_friction": {
                "closed_form_steady_radius": self.required_closed_form,
                "simulated_lock": self.required_simulated,
                "closed_loop_tracking_grid": self.required_tracking,
                "search_range": list(self.search_range),
            },
        }

    def to_markdown(self) -> str:
        """A table rendered from :meth:`to_dict`."""
        d = self.to_dict()
        req = d["required_brake_friction"]
        lines = [
            f"Brake abstraction study ({d['status']}): Turn Right from steady walking, "
            f"tolerance |rho/R - 1| <= {self.tolerance:g}, lock within {self.max_lock_time:g} s.",
            "",
            "| b_max | push | rho/R final | rho/R steady (closed form) | time to lock (s) "
            "| max circle dev./R |",
            "| ---: | --- | ---: | ---: | ---: | ---: |",
        ]
        for row in d["rows"]:
            ss = row["steady_radius_ratio"]
            steady = "—" if ss is None else f"{ss:.4f}"
            lock = "never" if row["time_to_lock"] is None else f"{row['time_to_lock']:.3f}"
            lines.append(
                f"| {row['brake_friction']:g} | {row['push']} | {row['final_radius_ratio']:.4f} "
                f"| {steady} | {lock} | {row['circle_deviation']:.4f} |"
            )
        if d["tracking"]:
            lines += [
                "",
                "Closed loop (sampled law, walking user) versus the kinematic closed loop, at equal"
                " travelled distance:",
                "",
                "| b_max | push | max abs(l_dyn - l_kin) | max abs(theta_dyn - theta_kin) "
                "| final band dyn / kin | mean speed (m/s) |",
                "| ---: | --- | ---: | ---: | ---: | ---: |",
            ]
            for t in d["tracking"]:
                lines.append(
                    f"| {t['brake_friction']:g} | {t['push']} | {t['max_l_error']:.4f} "
                    f"| {t['max_theta_error']:.4f} | {t['final_band_dynamic']:.4f} / "
                    f"{t['final_band_kinematic']:.4f} | {t['mean_speed']:.3f} |")
        sim = req["simulated_lock"]
        trk = req["closed_loop_tracking_grid"]
        lines += [
            "",
            f"b_max needed, steady radius (closed form): {req['closed_form_steady_radius']:.4g} "
            "N·m·s/rad",
            "b_max needed, lock in time and stay locked (simulated, bisection): "
            + ("not bracketed" if sim is None else f"{sim:.4g} N·m·s/rad"),
        ]
        if d["tracking"]:
            lines.append(
                f"b_max needed, closed-loop tracking error <= {self.tracking_tolerance:g} "
                "(grid): " + ("none on the grid" if trk is None else f"{trk:g} N·m·s/rad"))
        return "\n".join(lines) + "\n"


def _locks(
    model: BrakeModel, pushes: tuple[ConstantPush | NoisyPush, ...], duration: float,
    step: float, tolerance: float, max_lock_time: float,
) -> bool:
    for push in pushes:
        r = turn_response(model, push, duration=duration, step=step, tolerance=tolerance)
        if not r.time_to_lock <= max_lock_time:
            return False
    return True


def abstraction_study(
    params: WalkerParameters | None = None,
    *,
    brake_frictions: tuple[float, ...] = (0.3, 1.0, 3.0, 10.0, 30.0),
    pushes: tuple[ConstantPush | NoisyPush, ...] | None = None,
    tolerance: float = 0.01,
    max_lock_time: float = 0.2,
    duration: float = 2.0,
    step: float = 0.02,
    search_range: tuple[float, float] = (0.1, 1000.0),
    bisection_steps: int = 12,
    holding_capacity: float | None = None,
    seed: int = 0,
    closed_loop: bool = True,
    tracking_tolerance: float = 0.05,
    tracking_start: tuple[float, float] = (2.0, 0.0),
    tracking_length: float = 15.0,
) -> AbstractionStudy:
    """Run the study (see the module docstring).

    Parameters
    ----------
    params : WalkerParameters, optional
        Defaults to :class:`WalkerParameters` (assumed rollator values).
    brake_frictions : tuple of float
        Grid of ``b_max`` (N·m·s/rad).
    pushes : tuple, optional
        Defaults to :func:`default_pushes` with ``seed``.
    tolerance, max_lock_time : float
        The abstraction holds when ``|rho/R - 1| <= tolerance`` from ``max_lock_time`` s on.
    duration, step : float
        Length of each Turn Right (s) and the push re-sampling step (s).
    search_range : (float, float)
        Bracket of the bisection on ``b_max``.
    bisection_steps : int
        Halvings of the bracket in ``log b_max``.
    closed_loop : bool
        Also run the closed-loop comparison at each ``b_max`` (walking user: straight,
        steering against with ``N = F_0 d / 8``, and with OU noise ``0.5 F_0``,
        ``F_0 d / 20``).
    tracking_tolerance : float
        Accepted ``max |l_dyn - l_kin|`` (normalised).
    tracking_start, tracking_length : (float, float), float
        Initial ``(l_tilde, theta_tilde)`` and normalised distance of the closed loop.
    """
    params = params or WalkerParameters()
    if not brake_frictions or len(brake_frictions) > 100 or any(
        isinstance(b, bool) or not isinstance(b, int | float) or not 1e-6 <= b <= 1e4
        for b in brake_frictions  # below 1e-6 (1e-300) b + b_w rounds to b_w: rho/R = 1/0
    ):
        raise InvalidArgument("brake_frictions", brake_frictions,
                              "1 to 100 numbers in [1e-6, 1e4] N·m·s/rad")
    check_integer("bisection_steps", bisection_steps, 1, 60)
    if not (isinstance(tolerance, int | float) and 0.0 < tolerance < 1.0):
        raise InvalidArgument("tolerance", tolerance, "a number in (0, 1)")
    if not (isinstance(max_lock_time, int | float) and 0.0 < max_lock_time < duration):
        raise InvalidArgument("max_lock_time", max_lock_time, f"a time in (0, {duration}) s")
    lo, hi = search_range
    if not (0.0 < lo < hi):
        raise InvalidArgument("search_range", search_range, "0 < low < high")
    pushes = pushes if pushes is not None else default_pushes(params, seed=seed)

    def model(b: float) -> BrakeModel:
        return BrakeModel(
            params=dataclasses.replace(params, max_brake_friction=float(b)),
            holding_capacity=holding_capacity,
        )

    rows = tuple(
        StudyRow(brake_friction=float(b), response=turn_response(
            model(b), push, duration=duration, step=step, tolerance=tolerance))
        for b in brake_frictions for push in pushes
    )
    constant = [p for p in pushes if isinstance(p, ConstantPush)]
    closed = max(
        (required_friction_closed_form(params, force=p.force, torque=p.torque,
                                       tolerance=tolerance) for p in constant),
        default=math.nan,
    )
    required: float | None = None
    if _locks(model(hi), pushes, duration, step, tolerance, max_lock_time) and not _locks(
        model(lo), pushes, duration, step, tolerance, max_lock_time
    ):
        a, b = math.log(lo), math.log(hi)
        for _ in range(bisection_steps):
            mid = 0.5 * (a + b)
            if _locks(model(math.exp(mid)), pushes, duration, step, tolerance, max_lock_time):
                b = mid
            else:
                a = mid
        required = math.exp(b)
    tracking: list[TrackingComparison] = []
    if closed_loop:
        f0 = walking_force(params)
        d = params.axle_length
        users = (
            WalkingPush.for_walker(params),
            WalkingPush.for_walker(params, torque=f0 * d / 8.0),
            WalkingPush.for_walker(params, noise=NoisyPush(
                force=0.0, force_std=0.5 * f0, torque_std=f0 * d / 20.0, seed=seed,
                horizon=600.0)),
        )
        for b in brake_frictions:
            for user in users:
                tracking.append(closed_loop_comparison(
                    model(b), user, start=tracking_start, length=tracking_length))
    return AbstractionStudy(
        params=params,
        tracking=tuple(tracking),
        tracking_tolerance=float(tracking_tolerance),
        tolerance=float(tolerance),
        max_lock_time=float(max_lock_time),
        pushes=tuple(p.describe() for p in pushes),
        rows=rows,
        required_closed_form=float(closed),
        required_simulated=required,
        search_range=(float(lo), float(hi)),
        detail=(
            "Dynamic model of eqs. kin, f2t, WheelDynFinal3, Brakes, Brakes2 with pure rolling; "
            "parameters are assumed rollator values (WalkerParameters), not measurements."
        ),
    )
