r"""The interval one-step map of the sampled path follower, with set-valued disturbances.

The sampled controller holds the one path-following law (``hybrid.law.held_demand``; paper,
"Following the Path") for one sample period ``T_s = 1/f``: with ``e = wrap(theta + delta(l))``,
``u = -1`` where ``e > 0``, ``u = +1`` where ``e < 0``, and on ``M`` (``e = 0`` exactly) the
action nearest ``u_eq`` (``-1``, ``0`` or ``+1``).  This layer may not import ``hybrid``, so the
rule is enclosed here: a cell on which ``e > 0`` is possible may turn right, ``e < 0`` turn
left, and ``e = 0`` any of the three actions (so the enclosure covers ``held_demand`` whatever
``u_eq`` is).  On a straight path a held turn ``u = +-1`` is a circle arc
(``kinematics.arc_flow``) and Go Straight a line; over a time ``s``

.. math::

    \tilde\theta \mapsto \tilde\theta + u s,\qquad
    \tilde l \mapsto \tilde l + 2\sin(s/2)\,\sin(\tilde\theta + u s/2)\ (u = \pm 1),
    \qquad \tilde l \mapsto \tilde l + s \sin\tilde\theta\ (u = 0),

the first being ``l0 - (cos(theta0 + u s) - cos theta0)/u`` rewritten without cancellation.

Disturbances, all set-valued (every element of the set is covered):

* **speed** ``v(t) in [v_lo, v_hi]`` (m/s), any measurable function of time, free within a
  sample: a held action traces the same arc whatever the speed, so only the arc lengths
  matter, and each sub-step of a sample (below) has its own length ``s_i in rho_i [h_lo, h_hi]``,
  ``h = v T_s / R``, independently of the other; the heading shift and the ``l`` increment are
  both enclosed over the two lengths taken independently;
* **input delay** ``d`` (s): the command decided at sample ``k`` acts from ``t_k + d``; with
  ``d = (m + rho) T_s``, step ``k`` applies ``u_{k-m-1}`` for ``rho h`` then ``u_{k-m}``.  The
  pending commands are a queue of bits carried in the state;
* **measurement error** ``|n_l| <= N_l`` (m), ``|n_theta| <= N_theta`` (rad): the decision is
  taken on ``e`` enclosed over the widened box;
* **path curvature** ``|c| <= K`` (1/m), any measurable ``c(s)``: with ``kappa = c R``,
  ``theta' = u - kappa cos(theta)/(1 - kappa l)`` (eq. ``kin``), so over a time ``s`` the heading
  moves ``u s + [-eps s, eps s]`` and ``l`` moves the straight-path amount ``+- eps s^2 / 2``,
  ``eps = kappa_max / (1 - kappa_max L)`` for ``|l| <= L`` (``sin`` is 1-Lipschitz).

Cells: ``l`` on a grid of exact binary width ``w_l``; ``theta`` on the lattice ``j w_theta`` with
``w_theta = h_hi / m_theta`` (real, not rounded), so that without speed spread, curvature or a
fractional delay a held turn shifts the heading by exactly ``m_theta`` cells (computed in exact
rational arithmetic).  The transcendental parts are enclosed with python-flint ``arb`` per
heading cell; the additions ``l + Delta l`` are done in IEEE double rounded outward
(``nextafter``), which is rigorous because IEEE addition is correctly rounded.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from functools import lru_cache

import numpy as np
from flint import arb

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument, check_finite
from friwalk_verify.model.controller_settings import ControllerSettings
from friwalk_verify.outcomes import ArrayFields

__all__ = ["BandSettings", "StepTables", "build_tables", "down", "up", "CODE", "MAX_QUEUE"]

#: Largest number of pending commands (the delay queue) the certificate carries.
MAX_QUEUE = 7
#: Code of each held action in the queue (two bits per pending command).
CODE = {-1: 0, 1: 1, 0: 2}


def down(x: arb) -> float:
    """A float ``<=`` every point of the ball ``x`` (certified by an ``arb`` comparison)."""
    f = math.nextafter(float(x.lower()), -math.inf)
    while not bool(arb(f) <= x):
        f = math.nextafter(f, -math.inf)
    return f


def up(x: arb) -> float:
    """A float ``>=`` every point of the ball ``x``."""
    f = math.nextafter(float(x.upper()), math.inf)
    while not bool(arb(f) >= x):
        f = math.nextafter(f, math.inf)
    return f


@dataclass(frozen=True, kw_only=True)
class BandSettings(ControllerSettings):
    """Controller rate and disturbances of one band certificate, in physical units.

    Attributes
    ----------
    rate, speed, delay, noise_l, noise_theta, curvature
        The six settings of
        :class:`~friwalk_verify.model.controller_settings.ControllerSettings` (units and
        defaults there), checked here against the certificate's limits.
    params : WalkerParameters
        Gives ``R``; its ``speed`` is not used (``speed`` above is).
    """

    params: WalkerParameters = field(default_factory=WalkerParameters)

    def __post_init__(self) -> None:
        rate = check_finite("rate", self.rate)
        if not 0.0 < rate <= 1000.0:
            raise InvalidArgument("rate", self.rate, "a controller rate in (0, 1000] Hz")
        if len(self.speed) != 2:
            raise InvalidArgument("speed", self.speed, "a pair (v_lo, v_hi) in m/s")
        lo, hi = (check_finite("speed", v) for v in self.speed)
        if not 0.0 < lo <= hi <= 5.0:
            raise InvalidArgument("speed", self.speed, "0 < v_lo <= v_hi <= 5 m/s")
        delay = check_finite("delay", self.delay)
        if not 0.0 <= delay < MAX_QUEUE / rate:
            raise InvalidArgument("delay", self.delay, f"a delay in [0, {MAX_QUEUE}/rate) s "
                                  f"= [0, {MAX_QUEUE / rate:g}) s")
        for name in ("noise_l", "noise_theta", "curvature"):
            value = check_finite(name, getattr(self, name))
            if value < 0.0:
                raise InvalidArgument(name, value, "a non-negative bound")
        if self.noise_l > 0.1 or self.noise_theta > 0.5:
            raise InvalidArgument("noise", (self.noise_l, self.noise_theta),
                                  "noise_l <= 0.1 m and noise_theta <= 0.5 rad")
        if self.curvature * self.params.turning_radius >= 0.5:
            raise InvalidArgument("curvature", self.curvature,
                                  f"a bound below 0.5/R = {0.5 / self.params.turning_radius:g} 1/m")

    @property
    def h(self) -> tuple[float, float]:
        """The normalised step range ``v T_s / R`` (floats, for simulation and display)."""
        scale = 1.0 / (self.rate * self.params.turning_radius)
        return self.speed[0] * scale, self.speed[1] * scale

    @property
    def delay_split(self) -> tuple[int, Fraction]:
        """``(m, rho)`` with ``d f = m + rho``, ``0 <= rho < 1`` (exact rational)."""
        x = Fraction(self.delay) * Fraction(self.rate)
        m = math.floor(x)
        return m, x - m

    @property
    def queue_length(self) -> int:
        """Pending commands carried in the state: ``m + 1`` if ``rho > 0`` else ``m``."""
        m, rho = self.delay_split
        return m + (1 if rho > 0 else 0)

    @property
    def turning_radius_m(self) -> float:
        """The walker's turning radius ``R`` in m."""
        return self.params.turning_radius

    #: The JSON object: physical units in the keys.
    JSON_FIELDS = ("rate", "speed", "delay", "noise_l", "noise_theta", "curvature",
                   "turning_radius_m", "h")
    JSON_KEYS = {"rate": "rate_hz", "speed": "speed_m_s", "delay": "delay_s",
                 "noise_l": "noise_l_m", "noise_theta": "noise_theta_rad",
                 "curvature": "curvature_per_m"}


@dataclass(frozen=True, kw_only=True, repr=False)
class StepTables(ArrayFields):
    """Float enclosures, rounded outward, of the one-step map on a cell grid.

    Attributes
    ----------
    w_l : float
        ``l`` cell width (exact binary); cell ``i`` is ``[i w_l, (i+1) w_l]``, ``i`` from
        ``-n_l`` to ``n_l - 1`` (array index ``i + n_l``).
    n_l, n_theta : int
        Half-sizes of the grid; heading cell ``j`` is ``[j w_theta, (j+1) w_theta]``.
    theta_lo, theta_hi : ndarray (2 n_theta,)
        Float bounds of each heading cell.
    delta_lo, delta_hi : ndarray (2 n_l,)
        Enclosure of ``delta`` over each ``l`` cell widened by the ``l`` noise.
    shift_lo, shift_hi : ndarray (9,) of int
        Heading cells reached from cell ``j``: ``j + shift_lo[c] .. j + shift_hi[c]`` for the
        command pair ``c = 3 code(a) + code(b)`` (:data:`CODE`).
    dl_lo, dl_hi : ndarray (9, 2 n_theta)
        Enclosure of the ``l`` increment of one step per command pair and heading cell.
    eps : float
        Curvature widening rate used (``0`` on a straight path).
    """

    settings: BandSettings
    w_l: float
    w_theta: float
    n_l: int
    n_theta: int
    theta_lo: np.ndarray
    theta_hi: np.ndarray
    delta_lo: np.ndarray
    delta_hi: np.ndarray
    shift_lo: np.ndarray
    shift_hi: np.ndarray
    dl_lo: np.ndarray
    dl_hi: np.ndarray
    eps: float = 0.0
    noise_theta: float = 0.0


def _shift_cells(settings: BandSettings, m_theta: int, a: int, b: int,
                 eps_h: arb, w: arb) -> tuple[int, int]:
    """Heading-cell shift range of one step with commands ``a`` (first ``rho h``), ``b``."""
    _, rho = settings.delay_split
    r_lo = Fraction(settings.speed[0]) / Fraction(settings.speed[1])
    # the speed is free within the sample: the two sub-steps have independent lengths
    # s1 in rho [r_lo, 1] h_hi and s2 in (1 - rho) [r_lo, 1] h_hi (h_hi = m w), exact
    parts = [sorted([u * f * r_lo * m_theta, u * f * m_theta]) for u, f in ((a, rho),
                                                                            (b, 1 - rho))]
    ends = [parts[0][0] + parts[1][0], parts[0][1] + parts[1][1]]
    widen = eps_h / w  # curvature: +-eps h in cells (h <= h_hi)
    lo_cells = math.floor(ends[0]) if widen.is_zero() else math.floor(
        float((arb(ends[0].numerator) / ends[0].denominator - widen).lower()) - 1e-9)
    hi_cells = math.ceil(ends[1]) if widen.is_zero() else math.ceil(
        float((arb(ends[1].numerator) / ends[1].denominator + widen).upper()) + 1e-9)
    return lo_cells, hi_cells


def _arc_dl(theta: arb, u: int, s: arb) -> arb:
    """``l`` increment of a held action over a time ``s``: an arc, or a line for ``u = 0``."""
    if u == 0:
        return s * theta.sin()
    return 2 * (s / 2).sin() * (theta + u * s / 2).sin()


@lru_cache(maxsize=16)
def _delta_cells(delta_fn: object, w_l: float, n_l: int) -> tuple[np.ndarray, np.ndarray]:
    """Float bounds of ``delta`` over the cells ``[i w_l, (i+1) w_l]``, ``-n_l <= i < n_l``."""
    edges = np.arange(-n_l, n_l + 1) * w_l  # exact binary floats
    d_lo = np.empty(2 * n_l)
    d_hi = np.empty(2 * n_l)
    for k in range(2 * n_l):
        enc = delta_fn.enclose(float(edges[k]), float(edges[k + 1]))  # type: ignore[attr-defined]
        if not enc.is_finite():
            raise InvalidArgument("delta", str(delta_fn.expr),  # type: ignore[attr-defined]
                                  f"a delta enclosable on [{edges[k]}, {edges[k + 1]}]")
        d_lo[k], d_hi[k] = down(enc.lo), up(enc.hi)
    return d_lo, d_hi


def build_tables(delta_fn: object, settings: BandSettings, *, l_extent: float,
                 theta_extent: float, l_cells_per_h: int = 128,
                 theta_cells_per_h: int = 16) -> StepTables:
    """Enclose the one-step map on the grid ``|l| <= l_extent``, ``|theta| <= theta_extent``.

    Parameters
    ----------
    delta_fn : friwalk_verify.certify.interval.enclosure.RealFunction
        ``delta`` with its interval enclosure.
    settings : BandSettings
        Rate and disturbances.
    l_extent, theta_extent : float
        Half-widths of the grid (normalised ``l``, rad); ``theta_extent + max h < pi/2`` is
        required so that ``sin`` is monotone on every arc of the grid.
    """
    R = settings.params.turning_radius
    h_lo_f, h_hi_f = settings.h
    h_hi = arb(settings.speed[1]) / (arb(settings.rate) * arb(R))
    h_lo = arb(settings.speed[0]) / (arb(settings.rate) * arb(R))
    if theta_extent + 2 * h_hi_f >= math.pi / 2:
        raise InvalidArgument("theta_extent", theta_extent, "a grid with |theta| + 2h < pi/2")
    w_l = 2.0 ** math.floor(math.log2(h_hi_f / l_cells_per_h))
    n_l = int(math.ceil(l_extent / w_l))
    w = h_hi / theta_cells_per_h
    n_theta = int(math.ceil(theta_extent / float(w.mid())))
    j = np.arange(-n_theta, n_theta)
    theta_lo = np.array([down(int(k) * w) for k in j])
    theta_hi = np.array([up((int(k) + 1) * w) for k in j])
    # curvature: eps = kappa / (1 - kappa L), L = the grid's l extent
    kappa = arb(settings.curvature) * arb(R)
    L = arb(n_l) * arb(w_l) + h_hi  # |l| during a step from the grid
    eps = kappa / (1 - kappa * L) if settings.curvature > 0 else arb(0)
    # delta over each l cell, then the widened range for the l noise
    d_lo, d_hi = (a.copy() for a in _delta_cells(delta_fn, w_l, n_l))
    spread = int(math.ceil(settings.noise_l / R / w_l + 1e-9)) if settings.noise_l > 0 else 0
    if spread:
        pad_lo = np.pad(d_lo, spread, mode="edge")
        pad_hi = np.pad(d_hi, spread, mode="edge")
        d_lo = np.min([pad_lo[s:s + 2 * n_l] for s in range(2 * spread + 1)], axis=0)
        d_hi = np.max([pad_hi[s:s + 2 * n_l] for s in range(2 * spread + 1)], axis=0)
        # the edge padding repeats the last cell: beyond the grid delta is not enclosed, so the
        # outermost `spread` cells are marked undecidable by an infinite range
        d_lo[:spread] = d_lo[-spread:] = -math.inf
        d_hi[:spread] = d_hi[-spread:] = math.inf
    if float(np.max(np.abs(np.concatenate([d_lo, d_hi])[np.isfinite(np.concatenate(
            [d_lo, d_hi]))]))) + theta_extent + settings.noise_theta >= math.pi:
        raise InvalidArgument("l_extent", l_extent, "a grid on which |theta + delta| < pi "
                              "(no wrap of the heading error)")
    _, rho_q = settings.delay_split
    rho = arb(rho_q.numerator) / rho_q.denominator
    hball = arb.union(h_lo, h_hi)
    shift_lo = np.zeros(9, int)
    shift_hi = np.zeros(9, int)
    dl_lo = np.zeros((9, 2 * n_theta))
    dl_hi = np.zeros((9, 2 * n_theta))
    eps_h = eps * h_hi
    curv_l = eps * h_hi * h_hi / 2
    for a in (-1, 1, 0):
        for b in (-1, 1, 0):
            c = 3 * CODE[a] + CODE[b]
            shift_lo[c], shift_hi[c] = _shift_cells(settings, theta_cells_per_h, a, b, eps_h, w)
            s1, s2 = rho * hball, (1 - rho) * hball
            for k, jj in enumerate(j):
                th = arb.union(int(jj) * w, (int(jj) + 1) * w)
                inc = _arc_dl(th, a, s1) + _arc_dl(th + a * s1, b, s2)
                dl_lo[c, k] = down(inc - curv_l)
                dl_hi[c, k] = up(inc + curv_l)
    return StepTables(settings=settings, w_l=w_l, w_theta=float(w.mid()), n_l=n_l,
                      n_theta=n_theta, theta_lo=theta_lo, theta_hi=theta_hi, delta_lo=d_lo,
                      delta_hi=d_hi, shift_lo=shift_lo, shift_hi=shift_hi, dl_lo=dl_lo,
                      dl_hi=dl_hi, eps=up(eps), noise_theta=float(settings.noise_theta))
