r"""Independent soundness review of the closed-loop verdicts: seeded designs, verdict, second route.

Run from the worktree root (CPU measured on the shared 2-core machine: the 45 designs about
5 min, the graph batch and the adversarial set about 3 min each, ``--attack 250`` about a
minute per design)::

    .venv/bin/python -m tools.soundness_review --out review.jsonl      # every design
    .venv/bin/python -m tools.soundness_review --out review.jsonl --table   # the Markdown table
    .venv/bin/python -m tools.soundness_review --out review.jsonl --attack 250 --graph-only
    .venv/bin/python -m tools.soundness_review --out review.jsonl --subdomains
    .venv/bin/python -m tools.soundness_review --adversarial --out adversarial.jsonl
    .venv/bin/python -m tools.soundness_review --graph-batch --effort 2500 --out graph.jsonl

Each design of :func:`designs` (seeded: ``--seed``, default 2025, 45 designs of 13 families, a
few with curvature or another domain) gets the verdict of ``friwalk_verify.verify`` at a work
budget ``--effort`` (default 2000) and then the second route of ``tools/soundness_route.py``,
which shares no numerics with the certificate:

* ``verified``: every start of :func:`starts` (a regular grid, seeded uniform starts, the
  domain's corners and edges, points on and within 1e-9 / 1e-4 of the manifold and of the
  anti-manifold) must reach the ball |l̃| <= 1e-3 on the manifold, stay in the reach region R,
  and do so within the certified ``ball_time_bound``;
* ``refuted``: the counterexample is replayed (an equilibrium must hold its start, a
  "leaves region" start must leave R within the certified time, a periodic-orbit start must
  cycle);
* ``inconclusive``: the fraction of starts that converge is recorded (the coverage gap).

With ``--curvature K`` the route runs the constant-curvature paths κ = ±K·R (fewer starts: its
arcs are integrated by solve_ivp).  Everything the route says is **sampled evidence**; the
verdict is the package's certificate.  Output: one JSON object per design (``--out``, appended,
designs already there are skipped), and with ``--table`` a Markdown table of the file.
``--adversarial`` runs the hand-picked :data:`ADVERSARIAL` designs instead, ``--graph-batch``
the 24 of :func:`graph_designs` (steep near the path, for the transition graph); ``--attack N``
re-runs every ``proved`` straight-path design of the file from an N x N grid of D and from
the ends of its sliding stretches, on and next to M and A (:func:`attack_starts`);
``--subdomains`` judges the ``proved_subdomain`` of every inconclusive design of the file.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from tools.soundness_route import Law, simulate

__all__ = ["designs", "graph_designs", "ADVERSARIAL", "starts", "attack_starts", "attack",
           "review", "replays", "subdomain_check", "table"]

DOMAINS = [(-10.0, 10.0)] * 6 + [(-3.0, 3.0), (0.0, 5.0), (-20.0, 20.0), (-1.0, 8.0),
                                  (-5.0, 2.0)]


def _f(x: float) -> str:
    return f"{x:.3g}"


def designs(seed: int = 2025) -> list[dict[str, Any]]:
    """The seeded designs: text, domain, curvature (1/m or None) and family."""
    rng = np.random.default_rng(seed)
    u = rng.uniform
    out: list[dict[str, Any]] = []

    def add(family: str, text: str, curvature: float | None = None) -> None:
        dom = DOMAINS[int(rng.integers(len(DOMAINS)))] if curvature is None else (-3.0, 3.0)
        out.append({"family": family, "text": text, "domain": dom, "curvature": curvature})

    for _ in range(7):
        add("a*tanh(b*l)", f"{_f(u(0.5, 2.8))}*tanh({_f(math.exp(u(-1.2, 1.8)))}*l)")
    for _ in range(5):
        add("a*atan(b*l)", f"{_f(u(0.4, 1.95))}*atan({_f(math.exp(u(-0.7, 1.8)))}*l)")
    for _ in range(4):
        cap, a = u(0.6, 2.8), math.exp(u(-0.7, 1.8))
        add("a*l/sqrt(1+b*l**2)", f"{_f(a)}*l/sqrt(1 + {_f((a / cap) ** 2)}*l**2)")
    for _ in range(4):
        cap, a = u(0.6, 2.8), math.exp(u(-0.7, 1.8))
        add("a*l/(1+abs(b*l))", f"{_f(a)}*l/(1 + Abs({_f(a / cap)}*l))")
    for _ in range(5):
        a, b = u(0.5, 2.6), math.exp(u(-0.7, 1.8))
        add("saturation", f"Min(Max({_f(b)}*l, -{_f(a)}), {_f(a)})")
    for _ in range(3):
        a, b, c = u(0.6, 2.0), u(0.3, 2.0), u(0.01, 0.5)
        add("odd polynomial, capped", f"Min(Max({_f(b)}*l + {_f(c)}*l**3, -{_f(a)}), {_f(a)})")
    for _ in range(3):
        add("a*tanh(b*l) + c*l",
            f"{_f(u(0.6, 2.2))}*tanh({_f(math.exp(u(-0.7, 1.5)))}*l) + {_f(u(0.01, 0.12))}*l")
    for _ in range(4):
        add("two tanh", f"{_f(u(0.3, 1.6))}*tanh({_f(math.exp(u(-1.0, 0.5)))}*l)"
                        f" + {_f(u(0.2, 1.2))}*tanh({_f(math.exp(u(0.5, 2.0)))}*l)")
    for _ in range(2):
        add("asymmetric Max of two tanh",
            f"Max({_f(u(0.5, 2.0))}*tanh({_f(math.exp(u(-0.7, 1.2)))}*l),"
            f" {_f(u(0.5, 2.0))}*tanh({_f(math.exp(u(-0.7, 1.2)))}*l))")
    for _ in range(2):
        add("a*tanh(b*l) + c*tanh(l)**2",
            f"{_f(u(0.8, 2.0))}*tanh({_f(math.exp(u(-0.5, 1.2)))}*l)"
            f" + {_f(u(0.05, 0.4))}*tanh(l)**2")
    add("offset", f"{_f(u(0.8, 2.0))}*tanh({_f(math.exp(u(-0.5, 1.2)))}*l) - {_f(u(0.02, 0.2))}")
    add("shifted", f"{_f(u(0.8, 2.0))}*tanh({_f(math.exp(u(-0.5, 1.2)))}*(l - {_f(u(0.1, 1))}))")
    for _ in range(4):
        add("a*tanh(b*l), curved",
            f"{_f(u(0.6, 1.5))}*tanh({_f(math.exp(u(-1.2, 0.3)))}*l)", _f(u(0.03, 0.25)))
    for d in out:
        d["curvature"] = None if d["curvature"] is None else float(d["curvature"])
    return out


def graph_designs(seed: int = 7) -> list[dict[str, Any]]:
    """A second seeded batch aimed at the transition graph: steep slopes near the path (an
    infeasible stretch there), in the families where the graph verifies some designs."""
    rng = np.random.default_rng(seed)
    u = rng.uniform
    out = []
    for i in range(24):
        fam = i % 4
        if fam == 0:
            text = f"{_f(u(1.0, 2.2))}*tanh({_f(u(1.2, 6.0))}*l)"
        elif fam == 1:
            text = f"{_f(u(0.8, 1.5))}*atan({_f(u(1.5, 6.0))}*l)"
        elif fam == 2:
            cap, a = u(1.0, 2.2), u(1.5, 6.0)
            text = f"{_f(a)}*l/sqrt(1 + {_f((a / cap) ** 2)}*l**2)"
        else:
            text = (f"{_f(u(0.4, 1.0))}*tanh({_f(u(0.5, 2.0))}*l)"
                    f" + {_f(u(0.3, 0.8))}*tanh({_f(u(3.0, 8.0))}*l)")
        dom = DOMAINS[int(rng.integers(len(DOMAINS)))]
        out.append({"family": "graph batch", "text": text, "domain": dom, "curvature": None})
    return out


#: Hand-picked designs aimed at the certificate's edges (not seeded): a zero of sin δ between
#: D and the edge of R (arcs from D reach up to 2 radii beyond it), beyond R, non-monotone δ,
#: one-sided domains, the feasibility limit of π/2·tanh(k l) (k* ≈ 1.196822, from a bounded
#: scalar maximisation of (π/2) sech²x sin(π/2 tanh x)), steep designs, a tiny offset whose
#: equilibrium lies inside the ball, a curvature near the unique-projection limit κ|l| < 1.
ADVERSARIAL: list[dict[str, Any]] = [
    {"family": "adversarial", "text": t, "domain": dom, "curvature": k} for t, dom, k in [
        ("1.2*tanh(l)*(1 - l**2/121)", (-10.0, 10.0), None),      # sin δ = 0 at l = 11
        ("1.2*tanh(l)*(1 - l**2/141.61)", (-10.0, 10.0), None),   # at l = 11.9
        ("1.2*tanh(l)*(1 - l**2/156.25)", (-10.0, 10.0), None),   # at l = 12.5, outside R
        ("2*l*exp(-l**2/4) + 0.3*tanh(l)", (-10.0, 10.0), None),  # δ' < 0 for |l| > 1.5
        ("Abs(l)", (-3.0, 3.0), None),                             # not odd: l < 0 slides out
        ("3.3*tanh(l)", (-10.0, 10.0), None),                      # |δ| > π far out
        ("pi/2*tanh(l)", (2.0, 6.0), None),
        ("1.5*atan(2*l)", (-10.0, -4.0), None),
        ("pi/2*tanh(1.1956*l)", (-10.0, 10.0), None),              # max |u_eq| just below 1
        ("pi/2*tanh(1.198*l)", (-10.0, 10.0), None),               # just above 1
        ("1.5*tanh(20*l)", (-10.0, 10.0), None),
        ("Min(Max(10*l, -pi/2), pi/2)", (-10.0, 10.0), None),
        ("pi/2*tanh(l) + 1e-6", (-10.0, 10.0), None),              # l* ≈ -6.4e-7, in the ball
        ("pi/2*tanh(l) + 0.001*sin(5*l)", (-10.0, 10.0), None),
        ("pi/2*tanh(l)", (-10.0, 10.0), 0.25),                     # κ = 0.075, κ·12 = 0.9
        ("pi/2*tanh(2*l)", (-3.0, 3.0), 0.1),                      # infeasible and curved
    ]]


def starts(law: Law, domain: tuple[float, float], *, seed: int, dense: bool = True):
    """Grid, seeded uniform, corners and edges, on / near the manifold and anti-manifold."""
    lo, hi = domain
    rng = np.random.default_rng(seed)
    nl, nt, nr, nm = (31, 24, 300, 61) if dense else (7, 8, 40, 9)
    gl, gt = np.meshgrid(np.linspace(lo, hi, nl), np.linspace(-math.pi, math.pi, nt,
                                                             endpoint=False))
    ls, ts = [gl.ravel(), rng.uniform(lo, hi, nr)], [gt.ravel(), rng.uniform(-math.pi, math.pi,
                                                                             nr)]
    edge_t = np.concatenate([np.linspace(-math.pi, math.pi, 2 * nt, endpoint=False),
                             [math.pi - 1e-9]])
    for l_edge in (lo, hi):
        ls.append(np.full(edge_t.size, l_edge))
        ts.append(edge_t)
    ls += [np.linspace(lo, hi, nl)] * 2
    ts += [np.full(nl, -math.pi), np.full(nl, math.pi - 1e-9)]
    lm = np.unique(np.concatenate([np.linspace(lo, hi, nm), np.clip([0.0, 1e-3, -1e-3, 0.01,
                                                                    -0.01], lo, hi)]))
    for base in (0.0, math.pi):
        for off in (0.0, 1e-9, -1e-9, 1e-4, -1e-4):
            ls.append(lm)
            ts.append(base - law.value(lm) + off)
    l0 = np.concatenate(ls)
    th0 = np.mod(np.concatenate(ts) + math.pi, 2 * math.pi) - math.pi
    return l0, th0


def attack_starts(law: Law, domain: tuple[float, float], n: int = 200):
    """A dense n x n grid of D, plus starts at and next to every end of a sliding stretch
    (|u_eq| = 1 on M, sampled on a 1e-4 grid of D and bisected), on M, on A and off them."""
    lo, hi = domain
    gl, gt = np.meshgrid(np.linspace(lo, hi, n), np.linspace(-math.pi, math.pi, n,
                                                           endpoint=False))
    ls, ts = [gl.ravel()], [gt.ravel()]
    g = np.arange(lo, hi, 1e-4)
    q = np.abs(law.ueq(g)) - 1.0
    ends = []
    for i in np.flatnonzero(np.sign(q[1:]) != np.sign(q[:-1])):
        a, b = g[i], g[i + 1]
        for _ in range(60):
            m = 0.5 * (a + b)
            a, b = (m, b) if np.sign(abs(float(law.ueq(np.array(m)))) - 1) == np.sign(q[i]) \
                else (a, m)
        ends.append(0.5 * (a + b))
    if ends:
        near = np.concatenate([np.array(ends) + o for o in
                               (0.0, 1e-9, -1e-9, 1e-6, -1e-6, 1e-3, -1e-3)])
        near = near[(near >= lo) & (near <= hi)]
        for base in (0.0, math.pi):
            for off in (0.0, 1e-9, -1e-9, 1e-5, -1e-5, 0.01, -0.01):
                ls.append(near)
                ts.append(base - law.value(near) + off)
    l0 = np.concatenate(ls)
    th0 = np.mod(np.concatenate(ts) + math.pi, 2 * math.pi) - math.pi
    return l0, th0, len(ends)


def _region(domain):
    return min(domain[0], 0.0) - 2.0, max(domain[1], 0.0) + 2.0


def replays(text: str, cex: dict[str, Any], region, kappa: float = 0.0) -> tuple[bool, str]:
    """Replay a counterexample by the second route: does it really fail to converge?"""
    law = Law(text, kappa)
    edge = max(abs(region[0]), abs(region[1])) + 3.0
    kind = cex["kind"]
    if kind == "equilibrium":
        ls = float(np.mean(cex["l"]))
        s = np.sin(law.value(np.array([ls - 1e-6, ls + 1e-6])))
        r = simulate(law, np.array([ls]), -law.value(np.array([ls])), edge=edge)
        near = ls + np.array([-1e-3, 1e-3])
        rn = simulate(law, near, -law.value(near), edge=edge)
        ok = s[0] * s[1] < 0 and r.why[0] == "equilibrium" and abs(float(law.ueq(ls))) < 1
        stable = bool(np.all(rn.why == "equilibrium") and np.all(np.abs(rn.last_l - ls) < 1e-6))
        claim = cex.get("stability") == "stable"
        return ok and (stable or not claim), (
            f"sin δ changes sign at {ls:.9g}; start stays ({r.why[0]}); ±1e-3 on M end "
            f"{'/'.join(rn.why)} at {np.round(rn.last_l, 7).tolist()}")
    if kind == "leaves region":  # the run ends where it leaves R (|l| = edge of R)
        r = simulate(law, np.array([cex["l"]]), np.array([cex["theta"]]),
                     edge=max(abs(region[0]), abs(region[1])))
        left = r.l_max[0] >= region[1] or r.l_min[0] <= region[0]
        ok = left and r.why[0] == "edge" and r.time[0] <= cex["time_bound"] + 1e-6
        return bool(ok), f"ends {r.why[0]}, max |l| {r.max_abs_l[0]:.4g}, τ {r.time[0]:.4g}"
    r = simulate(law, np.array([cex["l"]]), np.array([cex["theta"]]), edge=edge)
    if kind == "periodic orbit":
        return bool(r.why[0] in ("cycle", "segments")), (
            f"ends {r.why[0]} after {r.segments[0]} segments, max |l| {r.max_abs_l[0]:.4g}")
    return False, f"unknown kind {kind}"


def review(d: dict[str, Any], *, effort: int, seed: int) -> dict[str, Any]:
    """The verdict of one design and the second route's judgement of it."""
    from friwalk_verify import verify
    from friwalk_verify.conventions import WalkerParameters

    t0 = time.process_time()
    rep = verify(d["text"], domain=tuple(d["domain"]), curvature=d["curvature"],
                 simulation=False, gain=False, effort=effort, closed_loop_timeout=1800.0)
    cpu = time.process_time() - t0
    cl = rep.to_dict()["closed_loop"]
    region = _region(d["domain"])
    edge = max(abs(region[0]), abs(region[1])) + 3.0
    kappas = [0.0]
    if d["curvature"]:
        k = d["curvature"] * WalkerParameters().turning_radius
        kappas = [k, -k]
    rec: dict[str, Any] = {**d, "effort": effort, "verdict": str(rep.verdict),
                           "status": cl["status"], "cpu_s": round(cpu, 1),
                           "evaluations": cl["evaluations"], "backstop": cl["backstop"],
                           "detail": cl["detail"][:160], "ball_time_bound":
                           cl["ball_time_bound"], "region": region,
                           "counterexample": cl["counterexample"]}
    t1 = time.process_time()
    n = conv = 0
    worst = reach = 0.0
    arcs = 0
    ends: dict[str, int] = {}
    over_r = 0.0
    anomalies: dict[str, int] = {}
    for k in kappas:
        law = Law(d["text"], k)
        l0, th0 = starts(law, d["domain"], seed=seed, dense=not k)
        r = simulate(law, l0, th0, edge=edge)
        n += l0.size
        ok = r.why == "ball"
        conv += int(ok.sum())
        assert np.all(np.isfinite(r.time[ok])), "a converged run without a finite time"
        if ok.any():
            worst = max(worst, float(r.time[ok].max()))
            reach = max(reach, float(r.reach[ok].max()))
            arcs = max(arcs, int(r.arcs[ok].max()))
        for w in r.why:
            ends[str(w)] = ends.get(str(w), 0) + 1
        over_r = max(over_r, float(np.max(r.l_max)) - region[1], region[0] - float(np.min(r.l_min)))
        for key, v in r.anomalies.items():
            anomalies[key] = anomalies.get(key, 0) + v
        if cl["status"] == "proved" and not ok.all():
            bad = np.flatnonzero(~ok)[:5]
            rec.setdefault("failing_starts", []).extend(
                [[float(l0[i]), float(th0[i]), str(r.why[i]), k] for i in bad])
    if not d["curvature"]:  # 40 of the starts again with solve_ivp arcs: the same ends?
        law = Law(d["text"])
        l0, th0 = starts(law, d["domain"], seed=seed)
        pick = np.random.default_rng(seed).choice(l0.size, 40, replace=False)
        a = simulate(law, l0[pick], th0[pick], edge=edge, max_segments=60)
        b = simulate(law, l0[pick], th0[pick], edge=edge, max_segments=60, ode=True)
        both = (a.why == "ball") & (b.why == "ball")
        gap = np.subtract(a.time, b.time, out=np.zeros(40), where=both)
        same = (a.why == b.why) & (np.abs(gap) < 1e-5)
        rec["ode_cross_check"] = f"{int(same.sum())} of 40"
    rec.update(route_cpu_s=round(time.process_time() - t1, 1), starts=n, converged=conv,
               worst_time=round(worst, 3), worst_reach=round(reach, 3),
               reaching_time_bound=cl["reaching_time_bound"], worst_arcs=arcs,
               switch_bound=cl["switch_bound"], ends=ends, anomalies=anomalies,
               beyond_region=round(over_r, 6))
    if cl["status"] == "proved":
        in_time = cl["ball_time_bound"] is None or worst <= cl["ball_time_bound"] + 1e-6
        in_time &= cl["reaching_time_bound"] is None or reach <= cl["reaching_time_bound"] + 1e-6
        in_time &= cl["switch_bound"] is None or arcs <= cl["switch_bound"]
        rec["agree"] = bool(conv == n and in_time and over_r <= 1e-9)
    elif cl["status"] == "refuted":
        ok, why = replays(d["text"], cl["counterexample"], region)  # the straight path
        rec.update(agree=ok, replay=why)
    else:
        rec["agree"] = "gap" if conv == n else "n/a"
    return rec


def attack(rec: dict[str, Any], n: int = 200) -> dict[str, Any]:
    """The dense attack on one ``proved`` straight-path record: :func:`attack_starts`."""
    law = Law(rec["text"])
    region = tuple(rec["region"])
    l0, th0, n_ends = attack_starts(law, tuple(rec["domain"]), n)
    r = simulate(law, l0, th0, edge=max(abs(region[0]), abs(region[1])) + 3.0)
    ok = r.why == "ball"
    ends: dict[str, int] = {}
    for w in r.why:
        ends[str(w)] = ends.get(str(w), 0) + 1
    worst = float(r.time[ok].max()) if ok.any() else 0.0
    reach = float(r.reach[ok].max()) if ok.any() else 0.0
    arcs = int(r.arcs[ok].max()) if ok.any() else 0
    beyond = max(float(np.max(r.l_max)) - region[1], region[0] - float(np.min(r.l_min)))
    bound = rec["ball_time_bound"]
    rbound = rec["reaching_time_bound"]
    agree = bool(ok.all() and beyond <= 1e-9 and (bound is None or worst <= bound + 1e-6)
                 and (rbound is None or reach <= rbound + 1e-6)
                 and (rec["switch_bound"] is None or arcs <= rec["switch_bound"]))
    bad = [[float(l0[i]), float(th0[i]), str(r.why[i])] for i in np.flatnonzero(~ok)[:5]]
    return {"text": rec["text"], "domain": rec["domain"], "starts": int(l0.size),
            "sliding_ends": n_ends, "converged": int(ok.sum()), "ends": ends,
            "worst_time": round(worst, 3), "ball_time_bound": bound,
            "worst_reach": round(reach, 3), "reaching_time_bound": rbound,
            "worst_arcs": arcs, "switch_bound": rec["switch_bound"],
            "beyond_region": round(beyond, 6), "agree": agree, "failing_starts": bad}


def subdomain_check(rec: dict[str, Any], *, seed: int) -> dict[str, Any]:
    """An inconclusive record's ``proved_subdomain`` (a proof for its starts), judged by the
    route from :func:`starts` of that subdomain (the verdict is re-run at the record's effort)."""
    from friwalk_verify import verify

    cl = verify(rec["text"], domain=tuple(rec["domain"]), curvature=rec["curvature"],
                simulation=False, gain=False, effort=rec["effort"],
                closed_loop_timeout=1800.0).to_dict()["closed_loop"]
    sub = cl["proved_subdomain"]
    out = {"text": rec["text"], "domain": rec["domain"], "status": cl["status"],
           "proved_subdomain": sub}
    if cl["status"] != "inconclusive" or sub is None or rec["curvature"]:
        return out
    law = Law(rec["text"])
    region = tuple(rec["region"])
    l0, th0 = starts(law, (sub[0], sub[1]), seed=seed)
    r = simulate(law, l0, th0, edge=max(abs(region[0]), abs(region[1])) + 3.0)
    ok = r.why == "ball"
    out.update(starts=int(l0.size), converged=int(ok.sum()), agree=bool(ok.all()),
               failing_starts=[[float(l0[i]), float(th0[i]), str(r.why[i])]
                               for i in np.flatnonzero(~ok)[:5]])
    return out


def table(path: Path) -> str:
    """The Markdown table of a review file."""
    rows = [json.loads(x) for x in path.read_text().splitlines() if x.strip()]
    out = ["| # | design | domain | K 1/m | effort | verdict | method | starts | converged |"
           " worst reach τ (bound) | worst ball τ (bound) | agrees |", "|" + " --- |" * 12]
    for i, r in enumerate(rows, 1):
        how = r["detail"].split(":")[0] if r["status"] != "refuted" else (
            "cex: " + r["counterexample"]["kind"])
        bound, rb = r["ball_time_bound"], r["reaching_time_bound"]
        worst = f"{r['worst_time']:.2f}" + (f" ({bound:.2f})" if bound else "")
        reach = f"{r['worst_reach']:.2f}" + (f" ({rb:.2f})" if rb else "")
        agree = {True: "yes", False: "**NO**"}.get(r["agree"], r["agree"])
        dom = f"[{r['domain'][0]:g}, {r['domain'][1]:g}]"
        out.append(f"| {i} | `{r['text']}` | {dom} | {r['curvature'] or '-'} | {r['effort']} |"
                   f" {r['verdict']} | {how[:40]} | {r['starts']} | {r['converged']} | {reach}"
                   f" | {worst} | {agree} |")
    return "\n".join(out)


def _key(d: dict[str, Any]) -> tuple[str, tuple[float, ...], float | None]:
    return d["text"], tuple(d["domain"]), d["curvature"]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--seed", type=int, default=2025)
    p.add_argument("--effort", type=int, default=2000)
    p.add_argument("--only", type=int, nargs="*", help="indices of designs to run")
    p.add_argument("--table", action="store_true")
    p.add_argument("--adversarial", action="store_true", help="the hand-picked designs")
    p.add_argument("--graph-batch", action="store_true",
                   help="the second seeded batch, aimed at the transition graph")
    p.add_argument("--attack", type=int, default=0, metavar="N",
                   help="re-run every proved design of --out from an N x N grid and the ends "
                        "of its sliding stretches (into OUT.attack.jsonl)")
    p.add_argument("--subdomains", action="store_true",
                   help="judge the proved_subdomain of every inconclusive design of --out "
                        "(into OUT.subdomains.jsonl)")
    p.add_argument("--graph-only", action="store_true",
                   help="--attack only the designs proved with arc enclosures (not the lemma)")
    a = p.parse_args(argv)
    if a.table:
        print(table(a.out))
        return 0
    if a.subdomains:  # every inconclusive record's proved subdomain
        for i, line in enumerate(a.out.read_text().splitlines()):
            rec = json.loads(line)
            if rec["status"] == "inconclusive":
                res = subdomain_check(rec, seed=a.seed + i)
                with a.out.with_suffix(".subdomains.jsonl").open("a") as fh:
                    fh.write(json.dumps(res) + "\n")
                print(res["text"], res["domain"], res["proved_subdomain"],
                      res.get("converged"), "/", res.get("starts"), "agree:",
                      res.get("agree"), flush=True)
        return 0
    if a.attack:  # the dense attack on every proved straight-path design of --out
        for line in a.out.read_text().splitlines():
            rec = json.loads(line)
            if rec["status"] == "proved" and not rec["curvature"] and (
                    rec["evaluations"] or not a.graph_only):
                res = attack(rec, a.attack)
                with a.out.with_suffix(".attack.jsonl").open("a") as fh:
                    fh.write(json.dumps(res) + "\n")
                print(res["text"], res["domain"], res["converged"], "/", res["starts"],
                      "worst", res["worst_time"], "bound", res["ball_time_bound"], "agree:",
                      res["agree"], flush=True)
        return 0
    done = set()
    if a.out.exists():
        done = {_key(json.loads(x)) for x in a.out.read_text().splitlines() if x.strip()}
    batch = ADVERSARIAL if a.adversarial else graph_designs() if a.graph_batch else designs(
        a.seed)
    for i, d in enumerate(batch):
        if (a.only and i not in a.only) or _key(d) in done:
            continue
        try:
            rec = review(d, effort=a.effort, seed=a.seed + i)
        except Exception as exc:  # a design the route cannot follow: say so, go on
            print(i, d["text"], "route error:", type(exc).__name__, str(exc)[:200], flush=True)
            continue
        with a.out.open("a") as fh:
            fh.write(json.dumps(rec) + "\n")
        print(i, rec["text"], rec["domain"], rec["verdict"], rec["cpu_s"], rec["converged"],
              "/", rec["starts"], "agree:", rec["agree"], flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
