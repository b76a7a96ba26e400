"""B is invariant, checked by an independent route: exact arcs from the points of B's cells.

The certificate encloses the one-step map with ``arb`` tables (``certify/band/step_map.py``).
This test does not use them.  It takes the points of every cell of ``B`` (its four corners, its
centre and two seeded interior points), decides, for each point, every action the disturbance
allows (the sign of ``e = theta + delta(l)`` over the noise box), and steps each by exact arcs
(closed form on a straight path; circle geometry on a path of constant curvature ``+-K``, which
may switch between the two sub-steps of a sample) for the extreme speeds of each sub-step taken
independently (the speed is free within a sample).  Every image must lie in a closed cell of
``B`` with the new queue of pending commands.  The queue code is restated here from its
documented meaning, not imported.

Issue 20: before the fix, speed ``[0.25, 0.5]`` m/s with a 0.01 s delay had images outside B.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest

from friwalk_verify.certify.band.search import certify_band
from friwalk_verify.certify.band.step_map import BandSettings
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.model.kinematics import frenet_rhs
from friwalk_verify.outcomes import Status

PAPER = ApproachFunction.parse("pi/2*tanh(l)")
DOMAIN = (0.1, 0.1)
#: Images within this distance of a cell of B count as in it (float rounding of the arcs).
TOL = 1e-12
VALUE = {0: -1.0, 1: 1.0, 2: 0.0}  # the queue's two-bit code of each held action
CODE = {-1.0: 0, 1.0: 1, 0.0: 2}


def _arc_straight(l, th, u, s):
    """Exact flow of a held action on a straight path (circle of radius 1, or a line)."""
    turn = u != 0
    safe_u = np.where(turn, u, 1.0)
    l_arc = l - (np.cos(th + safe_u * s) - np.cos(th)) / safe_u
    return np.where(turn, l_arc, l + s * np.sin(th)), th + u * s


def _arc_circle(l, th, u, s, kappa):
    """Exact flow on a circular path of normalised curvature ``kappa > 0`` (centre at origin).

    The walker at polar angle 0 and radius ``1/kappa - l`` (``l`` to the left, towards the
    centre of a counter-clockwise path) has heading ``pi/2 + theta``; it moves on a circle of
    radius 1 (``u = +-1``) or a line, and ``(l, theta)`` are read back from its position.
    """
    rho = 1.0 / kappa
    x, y = rho - l, np.zeros_like(l)
    psi = math.pi / 2 + th
    turn = u != 0
    safe_u = np.where(turn, u, 1.0)
    x2 = np.where(turn, x + (np.sin(psi + safe_u * s) - np.sin(psi)) / safe_u,
                  x + s * np.cos(psi))
    y2 = np.where(turn, y - (np.cos(psi + safe_u * s) - np.cos(psi)) / safe_u,
                  y + s * np.sin(psi))
    phi = np.arctan2(y2, x2)
    th2 = psi + u * s - phi - math.pi / 2
    return rho - np.hypot(x2, y2), np.angle(np.exp(1j * th2))


def _arc(l, th, u, s, kappa):
    if kappa == 0:
        return _arc_straight(l, th, u, s)
    if kappa > 0:
        return _arc_circle(l, th, u, s, kappa)
    l2, th2 = _arc_circle(-l, -th, -u, s, -kappa)  # mirror image: l, theta, u, kappa -> -
    return -l2, -th2


def test_circle_geometry_matches_the_frenet_model():
    """The curved-path arcs agree with RK4 on ``frenet_rhs`` (second route for the geometry)."""
    l, th = np.array([0.05, -0.03, 0.0]), np.array([0.1, -0.2, 0.02])
    for u in (-1.0, 1.0, 0.0):
        for kappa in (0.06, -0.06):
            l1, th1 = l.copy(), th.copy()
            n, s = 400, 0.05
            for _ in range(n):
                k1 = frenet_rhs(l1, th1, u, kappa)
                k2 = frenet_rhs(l1 + s / n / 2 * k1[0], th1 + s / n / 2 * k1[1], u, kappa)
                k3 = frenet_rhs(l1 + s / n / 2 * k2[0], th1 + s / n / 2 * k2[1], u, kappa)
                k4 = frenet_rhs(l1 + s / n * k3[0], th1 + s / n * k3[1], u, kappa)
                l1 = l1 + s / n / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
                th1 = th1 + s / n / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            l2, th2 = _arc(l, th, np.full(3, u), s, kappa)
            np.testing.assert_allclose(l2, l1, atol=1e-12)
            np.testing.assert_allclose(th2, th1, atol=1e-12)


def _points(cert, rng):
    """``(l, theta, q)`` at the corners, centre and two interior points of every cell of B."""
    g = cert.grid
    J, I = 2 * g["n_theta"], 2 * g["n_l"]
    keys = cert.keys
    i = keys % I - g["n_l"]
    j = (keys // I) % J - g["n_theta"]
    q = keys // (I * J)
    offsets = [(0, 0), (0, 1), (1, 0), (1, 1), (0.5, 0.5)]
    offsets += [tuple(rng.uniform(0, 1, 2)) for _ in range(2)]
    ls = np.concatenate([(i + a) * g["w_l"] for a, _ in offsets])
    ths = np.concatenate([(j + b) * g["w_theta"] for _, b in offsets])
    return ls, ths, np.tile(q, len(offsets))


def _decisions(l, th, s: BandSettings):
    """Boolean masks of the actions ``-1, +1, 0`` the noise allows at each point."""
    nl = s.noise_l / s.params.turning_radius
    grid = np.linspace(-1.0, 1.0, 9) if nl > 0 else np.zeros(1)
    d = np.stack([PAPER.value(l + g * nl) for g in grid])
    e_lo, e_hi = th - s.noise_theta + d.min(axis=0), th + s.noise_theta + d.max(axis=0)
    return {-1.0: e_hi > 0, 1.0: e_lo < 0, 0.0: (e_lo <= 0) & (e_hi >= 0)}


def _in_band(cert, l, th, q):
    g = cert.grid
    J, I = 2 * g["n_theta"], 2 * g["n_l"]
    found = np.zeros(len(l), bool)
    for dl in (-TOL, TOL):
        for dth in (-TOL, TOL):
            i = np.floor((l + dl) / g["w_l"]).astype(np.int64) + g["n_l"]
            j = np.floor((th + dth) / g["w_theta"]).astype(np.int64) + g["n_theta"]
            key = (q * J + j) * I + i
            pos = np.clip(np.searchsorted(cert.keys, key), 0, len(cert.keys) - 1)
            found |= cert.keys[pos] == key
    return found


def images_outside(cert, s: BandSettings, seed: int = 0) -> tuple[int, int]:
    """``(images outside B, images)`` of the exact one-step map from B's points."""
    rng = np.random.default_rng(seed)
    l, th, q = _points(cert, rng)
    x = Fraction(s.delay) * Fraction(s.rate)
    m = math.floor(x)
    rho = float(x - m)
    nq = m + (1 if rho > 0 else 0)
    pending = [np.vectorize(VALUE.get)((q >> (2 * t)) & 3) for t in range(nq)]  # u_{k-1-t}
    R = s.params.turning_radius
    h_lo, h_hi = (v / (s.rate * R) for v in s.speed)
    speeds = sorted({(a, b) for a in (h_lo, h_hi) for b in (h_lo, h_hi)})
    K = s.curvature * R
    curves = [(0.0, 0.0)] if K == 0 else [(a, b) for a in (-K, K) for b in (-K, K)]
    outside = total = 0
    for u, ok in _decisions(l, th, s).items():
        ul, uth, uq = l[ok], th[ok], q[ok]
        new = np.full(len(ul), u)
        b = new if m == 0 else pending[m - 1][ok]
        a = pending[nq - 1][ok] if rho > 0 else b
        q2 = ((uq << 2) | CODE[u]) & ((1 << (2 * nq)) - 1)
        for h1, h2 in speeds:
            for k1, k2 in curves:
                l1, th1 = _arc(ul, uth, a, rho * h1, k1)
                l2, th2 = _arc(l1, th1, b, (1 - rho) * h2, k2)
                inside = _in_band(cert, l2, th2, q2)
                outside += int((~inside).sum())
                total += len(inside)
    return outside, total


CONFIGS = {
    "nominal": {},
    "delay": {"delay": 0.03},
    "noise_l": {"noise_l": 0.003},
    "noise_theta": {"noise_theta": 0.02},
    "low_rate": {"rate": 20.0},
    "speed": {"speed": (0.25, 0.5)},
    "speed_delay": {"speed": (0.25, 0.5), "delay": 0.01},
    "curvature": {"curvature": 0.2},
}


@pytest.mark.parametrize("name", sorted(CONFIGS))
def test_every_exact_image_of_b_lies_in_b(name):
    s = BandSettings(**CONFIGS[name])
    cert = certify_band(PAPER, s, domain=DOMAIN)
    assert cert.status is Status.PROVED, cert.detail
    outside, total = images_outside(cert, s)
    assert total >= 7 * cert.cells  # every point stepped at least once
    assert outside == 0, f"{outside} of {total} exact images leave B"
