r"""The walker's dynamics with its brakes: rolling and held wheels, and the switch between them.

State: the pose ``(x, y, theta)`` and the wheel speeds ``z = (alpha_dot_r, alpha_dot_l)``; with
pure rolling ``z`` determines ``(v, omega)`` (:mod:`friwalk_verify.brakes.rolling`).  The
mechanics are ``M z_dot = tau`` with, per wheel (eq. ``WheelDynFinal3``),

.. math:: \tau = \tau^h + \tau^b - b_w \dot\alpha .

Brakes (eqs. ``Brakes``, ``Brakes2``): a **rolling** wheel feels the viscous brake
``tau^b = -b^b alpha_dot``; a **held** wheel (``alpha_dot = 0``) feels whatever torque keeps it
at rest.  In the paper that torque is ``-c^b tau^h``, with ``tau^h`` the torque reaching the hub;
under pure rolling the hub torque of a held wheel includes the inertial reaction of the body
driven by the other wheel, so the brake must supply

.. math:: \tau^b_i = \sum_{j\ \mathrm{rolling}} M_{ij}\,\ddot\alpha_j - \tau^h_i ,

which is ``-tau^h_i`` exactly when both wheels are held.  A held wheel **stays held while this
can be balanced**, ``|tau^b_i| <= c^b_i T_hold``; beyond that it slips and rolls again.  A
rolling wheel whose brake is engaged (``c^b > 0``) becomes held when its speed reaches zero
(a located crossing, not a rounded step) and the balance condition holds there.  Releasing the
brake (``c^b = 0``) frees a held wheel at once.  The holding capacity ``T_hold`` is not in the
paper; the default ``b_max |v| / r`` (the viscous brake torque at walking wheel speed) is an
assumption of this module.

Between events, with the hub torques and brake coefficients constant, the rolling wheels obey
the affine linear ODE ``z_dot = -M_FF^{-1} D_F z + M_FF^{-1} tau^h_F`` (``D = b^b + b_w``); it is
solved **exactly** in the modal basis of the symmetric pencil ``(M_FF, D_F)``.  The heading is
then exact too; ``x`` and ``y`` are integrated by a composite Simpson rule on ``substeps``
nodes.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from friwalk_verify.brakes.record import DynamicRecord, DynamicState, concatenate
from friwalk_verify.brakes.rolling import mass_matrix
from friwalk_verify.conventions import BrakeCommand, WalkerParameters
from friwalk_verify.errors import InvalidArgument

__all__ = ["BrakeModel", "advance",]


@dataclass(frozen=True, kw_only=True)
class BrakeModel:
    """The walker plus its brakes.

    Attributes
    ----------
    params : WalkerParameters
        Physical parameters (``r``, ``d``, ``m``, ``J``, ``J_w``, ``b_w``, ``b_max``, ``v``).
    holding_capacity : float or None
        ``T_hold`` in N·m, the largest hub torque a fully engaged (``c^b = 1``) brake balances
        on a held wheel; ``None`` means ``b_max |v| / r`` (an assumption; see module docs).
    substeps : int
        Simpson nodes per integration piece (even, >= 2).
    """

    params: WalkerParameters = field(default_factory=WalkerParameters)
    holding_capacity: float | None = None
    substeps: int = 8

    def __post_init__(self) -> None:
        if not isinstance(self.params, WalkerParameters):
            raise InvalidArgument("params", self.params, "a WalkerParameters")
        if self.holding_capacity is not None and not (
            isinstance(self.holding_capacity, int | float)
            and math.isfinite(self.holding_capacity)
            and self.holding_capacity > 0.0
        ):
            raise InvalidArgument("holding_capacity", self.holding_capacity, "a positive N·m")
        if not isinstance(self.substeps, int) or self.substeps < 2 or self.substeps % 2:
            raise InvalidArgument("substeps", self.substeps, "an even integer >= 2")

    @property
    def capacity(self) -> float:
        """``T_hold`` in N·m."""
        if self.holding_capacity is not None:
            return float(self.holding_capacity)
        p = self.params
        return p.max_brake_friction * abs(p.speed) / p.wheel_radius


def _phi1(x: np.ndarray) -> np.ndarray:
    """``(e^x - 1)/x`` with its limit 1 at 0."""
    small = np.abs(x) < 1e-6
    safe = np.where(small, 1.0, x)
    return np.where(small, 1.0 + x / 2.0, np.expm1(safe) / safe)


def _phi2(x: np.ndarray) -> np.ndarray:
    """``(e^x - 1 - x)/x^2`` with its limit 1/2 at 0."""
    small = np.abs(x) < 1e-3
    safe = np.where(small, 1.0, x)
    return np.where(small, 0.5 + x / 6.0 + x * x / 24.0, (np.expm1(safe) - safe) / safe**2)


def _nodes(flow: _Flow, span: float, substeps: int) -> list[np.ndarray]:
    """Uniform Simpson grids covering ``[0, span]``: ``8 substeps`` intervals over the first
    16 time constants of the fastest wheel mode (where the exponentials change), then
    ``substeps`` intervals over the rest."""
    fast = float(np.max(np.abs(flow.lam))) if flow.n else 0.0
    if fast * span <= 1.0:
        return [np.linspace(0.0, span, substeps + 1)]
    t_fast = min(span, 16.0 / fast)
    parts = [np.linspace(0.0, t_fast, 8 * substeps + 1)]
    if t_fast < span:
        parts.append(np.linspace(t_fast, span, substeps + 1))
    return parts


def _simpson_even(f: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Cumulative composite Simpson integral of ``f`` on the uniform grid ``t`` (an even number
    of intervals), at the even nodes; shape ``(len(t)//2 + 1, ...)``."""
    h = (t[-1] - t[0]) / (len(t) - 1)
    panels = h / 3.0 * (f[0:-1:2] + 4.0 * f[1::2] + f[2::2])
    return np.concatenate([np.zeros((1,) + f.shape[1:]), np.cumsum(panels, axis=0)])


@functools.lru_cache(maxsize=256)
def _modal_basis(
    m_key: tuple[float, ...], damping: tuple[float, ...]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(V, V^{-1}, lambda, M_FF)`` of ``z_dot = -M^{-1} D z`` by the symmetric pencil."""
    k = len(damping)
    mff = np.array(m_key).reshape(k, k)
    ev, evec = np.linalg.eigh(mff)
    half_inv = evec @ np.diag(ev**-0.5) @ evec.T
    half = evec @ np.diag(ev**0.5) @ evec.T
    mu, q = np.linalg.eigh(half_inv @ np.diag(damping) @ half_inv)
    return half_inv @ q, q.T @ half, -mu, mff


class _Flow:
    """Exact solution of the rolling wheels for one mode (held set fixed), from ``t = 0``."""

    def __init__(
        self, m: np.ndarray, damping: np.ndarray, tau_h: np.ndarray, z0: np.ndarray,
        held: tuple[bool, bool],
    ) -> None:
        self.free = [i for i in range(2) if not held[i]]
        self.m = m
        self.tau_h = tau_h
        f = self.free
        self.n = len(f)
        if self.n:
            self.v, v_inv, self.lam, mff = _modal_basis(
                tuple(m[np.ix_(f, f)].ravel().tolist()), tuple(damping[f].tolist()))
            self.w0 = v_inv @ z0[f]
            self.gamma = v_inv @ np.linalg.solve(mff, tau_h[f])

    def _modal(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.asarray(t, dtype=float)[..., None]
        x = self.lam * t
        w = np.exp(x) * self.w0 + t * _phi1(x) * self.gamma
        big_w = t * _phi1(x) * self.w0 + t * t * _phi2(x) * self.gamma
        return w, big_w, self.lam * w + self.gamma

    def speeds(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``z(t)``, ``int_0^t z`` and ``z_dot(t)``, each shape ``t.shape + (2,)``."""
        t = np.asarray(t, dtype=float)
        z = np.zeros(t.shape + (2,))
        iz = np.zeros(t.shape + (2,))
        dz = np.zeros(t.shape + (2,))
        if self.n:
            w, big_w, dw = self._modal(t)
            z[..., self.free] = w @ self.v.T
            iz[..., self.free] = big_w @ self.v.T
            dz[..., self.free] = dw @ self.v.T
        return z, iz, dz

    def holding_torque(self, t: np.ndarray, i: int) -> np.ndarray:
        """Brake torque that keeps held wheel ``i`` at rest: ``M_iF z_dot_F - tau^h_i``."""
        _, _, dz = self.speeds(t)
        return dz @ self.m[i] - self.tau_h[i]


def _capture(
    m: np.ndarray, damping: np.ndarray, tau_h: np.ndarray, z: np.ndarray,
    held: list[bool], caps: np.ndarray,
) -> list[bool]:
    """Release held wheels whose holding torque exceeds capacity (largest excess first)."""
    held = list(held)
    while any(held):
        flow = _Flow(m, damping, tau_h, z, (held[0], held[1]))
        excess = [
            abs(float(flow.holding_torque(np.array(0.0), i))) - caps[i] if held[i] else -np.inf
            for i in range(2)
        ]
        worst = int(np.argmax(excess))
        if excess[worst] <= 0.0:
            break
        held[worst] = False
    return held


def advance(
    model: BrakeModel,
    state: DynamicState,
    duration: float,
    command: BrakeCommand,
    hub_torque: np.ndarray,
) -> tuple[DynamicState, DynamicRecord]:
    """Integrate for ``duration`` s with constant brake ``command`` and hub torques (N·m).

    Parameters
    ----------
    model : BrakeModel
    state : DynamicState
        Start of the interval.
    duration : float
        Length in s (> 0).
    command : BrakeCommand
        ``b^b`` and ``c^b`` of both wheels (eqs. ``Brakes``, ``Brakes2``, ``BangBangBrake``).
    hub_torque : ndarray, shape (2,)
        ``(tau^h_r, tau^h_l)`` in N·m.

    Returns
    -------
    (DynamicState, DynamicRecord)
        The state at the end and the samples of the interval (both ends included).
    """
    from scipy.optimize import brentq

    p = model.params
    m = mass_matrix(p)
    tau_h = np.asarray(hub_torque, dtype=float)
    b = np.array([command.b_right, command.b_left])
    c = np.array([command.c_right, command.c_left])
    damping = b + p.rolling_friction
    caps = c * model.capacity
    r, d = p.wheel_radius, p.axle_length

    t0, pose = state.t, np.array([state.x, state.y, state.theta])
    z = np.array(state.wheel_speeds, dtype=float)
    held = [bool(h) and ci > 0.0 for h, ci in zip(state.held, c, strict=True)]
    # a still wheel with its brake engaged is captured if the brake can balance it
    for i in range(2):
        if not held[i] and c[i] > 0.0 and z[i] == 0.0:
            held[i] = True
    held = _capture(m, damping, tau_h, z, held, caps)
    z[np.array(held)] = 0.0

    records: list[DynamicRecord] = []
    elapsed = 0.0
    distance = state.distance
    for _ in range(64):  # events per interval are few; the bound only guards against a bug
        span = duration - elapsed
        flow = _Flow(m, damping, tau_h, z, (held[0], held[1]))
        grid = np.linspace(0.0, span, model.substeps + 1)
        zs, _, dzs = flow.speeds(grid)
        event_t, event = span, None
        for i in range(2):
            if held[i]:
                margin = caps[i] - np.abs(flow.holding_torque(grid, i))
                bad = np.nonzero(margin < 0.0)[0]
                if bad.size and bad[0] == 0:  # cannot be balanced now: slips at once
                    event_t, event = 0.0, ("slip", i)
                elif bad.size:
                    k = int(bad[0])
                    te = brentq(lambda t, i=i, fl=flow: caps[i] - abs(float(fl.holding_torque(
                        np.array(t), i))), grid[k - 1], grid[k], xtol=1e-14)
                    if te < event_t:
                        event_t, event = te, ("slip", i)
            elif c[i] > 0.0:
                s0 = np.sign(zs[0, i]) if zs[0, i] != 0.0 else np.sign(dzs[0, i])
                cross = np.nonzero(np.sign(zs[1:, i]) != s0)[0]
                if cross.size and s0 != 0.0:
                    k = int(cross[0]) + 1
                    if zs[k, i] == 0.0:
                        te = float(grid[k])
                    else:
                        te = brentq(lambda t, i=i, fl=flow: float(fl.speeds(np.array(t))[0][i]),
                                    grid[k - 1], grid[k], xtol=1e-14)
                    if te < event_t:
                        event_t, event = te, ("stop", i)
        # record the piece [0, event_t] at the even Simpson nodes
        if event_t > 0.0:
            t_parts: list[np.ndarray] = []
            x_parts: list[np.ndarray] = []
            y_parts: list[np.ndarray] = []
            th_parts: list[np.ndarray] = []
            z_parts: list[np.ndarray] = []
            px, py = pose[0], pose[1]
            for grid_t in _nodes(flow, event_t, model.substeps):
                zn, izn, _ = flow.speeds(grid_t)
                th_n = pose[2] + r / d * (izn[:, 0] - izn[:, 1])
                vn = r * (zn[:, 0] + zn[:, 1]) / 2.0
                xs_n = px + _simpson_even(vn * np.cos(th_n), grid_t)
                ys_n = py + _simpson_even(vn * np.sin(th_n), grid_t)
                px, py = xs_n[-1], ys_n[-1]
                skip = 1 if t_parts else 0
                t_parts.append(grid_t[::2][skip:])
                x_parts.append(xs_n[skip:])
                y_parts.append(ys_n[skip:])
                th_parts.append(th_n[::2][skip:])
                z_parts.append(zn[::2][skip:])
            nodes = np.concatenate(t_parts)
            xs, ys = np.concatenate(x_parts), np.concatenate(y_parts)
            theta, zn = np.concatenate(th_parts), np.concatenate(z_parts)
        else:
            nodes = np.zeros(1)
            xs, ys, theta = pose[:1].copy(), pose[1:2].copy(), pose[2:3].copy()
            zn = z[None, :].copy()
        _, iz_end, _ = flow.speeds(np.array(event_t))
        distance += abs(r * (iz_end[0] + iz_end[1]) / 2.0)
        records.append(DynamicRecord(
            ts=t0 + elapsed + nodes,
            poses=np.column_stack([xs, ys, theta]),
            wheel_speeds=zn,
            held=np.tile(np.array(held), (nodes.size, 1)),
        ))
        pose = np.array([xs[-1], ys[-1], theta[-1]])
        z = zn[-1].copy()
        elapsed += event_t
        if event is None:
            break
        kind, i = event
        z[i] = 0.0
        if kind == "slip":
            held[i] = False
        else:
            held = _capture(m, damping, tau_h, z, [held[0] or i == 0, held[1] or i == 1], caps)
        if elapsed >= duration:
            break
    else:  # pragma: no cover - a bug, not an input error
        raise RuntimeError("too many brake events in one interval")
    record = concatenate(records)
    end = DynamicState(
        t=t0 + duration, x=float(pose[0]), y=float(pose[1]), theta=float(pose[2]),
        wheel_speeds=(float(z[0]), float(z[1])), held=(held[0], held[1]),
        distance=float(distance),
    )
    return end, record
