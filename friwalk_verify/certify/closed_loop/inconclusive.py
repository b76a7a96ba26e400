r"""What an undecided closed-loop certificate tells its user: where, why, and what to try.

The box cover (:mod:`.cover`) leaves start boxes undecided; :func:`undecided_regions` groups
them into a few ranges of :math:`(\tilde l, \tilde\theta)`, :func:`reason_text` names the
steps that failed, :func:`proved_subdomain` gives the widest part of the domain that *is*
proved (every one of its start boxes decided), and :func:`suggestion` what to try.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["undecided_regions", "proved_subdomain", "reason_text", "suggestion"]


def reason_text(failures: Mapping[str, int]) -> str:
    """Why the nodes of the transition graph were left undecided, most frequent first."""
    if not failures:
        return "the work budget ran out before their arcs were enclosed"
    return "; ".join(f"{why}: {n}" for why, n in sorted(failures.items(), key=lambda kv: -kv[1]))


def suggestion(cover: Any, effort: int, backstop: bool,
               sub: tuple[float, float] | None, max_effort: int) -> str:
    """What to try after an inconclusive cover (more effort, a smaller domain, a design)."""
    parts = []
    if backstop:
        parts.append("a longer wall-clock backstop (closed_loop_timeout=)")
    if cover.evaluations >= effort:
        parts.append(f"more effort (effort={min(max_effort, 4 * effort)})")
    if sub is not None:
        parts.append(f"the proved subdomain [{sub[0]:.6g}, {sub[1]:.6g}] as the domain")
    parts.append("a gentler design near the undecided range (for delta(k*l), a smaller k)")
    return "try " + "; or ".join(parts)


def undecided_regions(boxes, *, most: int = 6) -> tuple[tuple[float, float, float, float], ...]:
    """Group undecided start boxes ``(l_lo, l_hi, theta_lo, theta_hi)`` into at most ``most``
    boxes covering them: boxes are merged along :math:`\tilde l` where they touch, then the
    closest groups are merged until ``most`` remain (each group carries its heading hull)."""
    groups: list[list[float]] = []
    for a, b, c, d in sorted(boxes):
        if groups and a <= groups[-1][1] + 1e-12:
            g = groups[-1]
            g[1], g[2], g[3] = max(g[1], b), min(g[2], c), max(g[3], d)
        else:
            groups.append([a, b, c, d])
    while len(groups) > most:
        k = min(range(len(groups) - 1), key=lambda i: groups[i + 1][0] - groups[i][1])
        g, h = groups[k], groups.pop(k + 1)
        groups[k] = [g[0], max(g[1], h[1]), min(g[2], h[2]), max(g[3], h[3])]
    return tuple((g[0], g[1], g[2], g[3]) for g in groups)


def proved_subdomain(domain: tuple[float, float], boxes) -> tuple[float, float] | None:
    """The widest interval of the domain that meets no undecided box (all its boxes decided)."""
    cuts = sorted((b[0], b[1]) for b in boxes)
    best, edge = None, domain[0]
    for a, b in [*cuts, (domain[1], domain[1])]:
        if a > edge and (best is None or a - edge > best[1] - best[0]):
            best = (edge, a)
        edge = max(edge, b)
    return best
