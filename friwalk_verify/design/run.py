r"""``design``: requirements and a family in, the best certified member out.

The search, on the Dask engine of ``sweep`` (:func:`friwalk_verify.sweep.engine.open_client`:
a local cluster by default, an existing scheduler with ``scheduler=``), in three rounds of
independent certificates:

1. **gain bisection** (built-in families): for each grid value of the other parameter, the
   largest feasible gain ``k*`` is bracketed by bisection on certificates
   (:func:`~friwalk_verify.certify.theorem.gain.largest_feasible_gain`).  Feasibility is
   monotone in the gain -- *proved*: :math:`u_{eq}^{(k)}(\tilde l) = k u_{eq}^{(1)}(k\tilde
   l)` -- so the gain grid is classified feasible / infeasible without a certificate per point,
   and the member at ``k*`` (rounded down to 4 digits) joins the grid;
2. **closed loop** of every member (``check``'s certificate).  Infeasible members are certified
   too, with the box cover's work budget ``effort``: a certificate that proves them
   is used as it is;
3. **band** (``robustness``'s certificate) of the proved members, in objective order, until one
   is accepted (``all_bands=True``: of every proved member).

The objective and the band are **not** assumed monotone in any parameter (no proof): every grid
member is certified.  Results are gathered in search order, so the answer does not depend on
the number of workers.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Any

from friwalk_verify.design.evaluate import band_task, closed_loop_task, gain_task
from friwalk_verify.design.families import Family, Parameter, value_text
from friwalk_verify.design.families import family as builtin_family
from friwalk_verify.design.requirements import DesignRequirements
from friwalk_verify.design.result import OBJECTIVES, DesignResult, Member
from friwalk_verify.errors import InvalidArgument, check_flag

__all__ = ["design", "make_family", "DEFAULT_GRID", "DEFAULT_EFFORT"]

#: Grid points of the first parameter and of the second (the gain) in the default search.
DEFAULT_GRID = (3, 4)
#: The reason of a proved member whose band was not needed (it cannot be chosen).
NOT_NEEDED = "not chosen: no better than an accepted member (band not needed)"
#: Band certificates per round when only the needed ones are computed (not the worker count).
BAND_ROUND = 2
#: Default work budget of the box cover for members the one-revolution lemma does not prove.
DEFAULT_EFFORT = 100


def _check_parameters(parameters: Any) -> None:
    """``None`` or a mapping of names to ``(lo, hi)`` pairs, else raise (a string ``"12"`` is
    not the pair ``("1", "2")``)."""
    from collections.abc import Mapping

    if parameters is None:
        return
    if not isinstance(parameters, Mapping):
        raise InvalidArgument("parameters", parameters, "a dict of name -> (lo, hi)")
    for name, pair in parameters.items():
        if (not isinstance(name, str) or isinstance(pair, str | bytes)
                or not hasattr(pair, "__len__") or len(pair) != 2):
            raise InvalidArgument(f"parameters[{name!r}]", pair, "a pair (lo, hi)")


def make_family(family: str | Family, parameters: dict[str, tuple[str, str]] | None) -> Family:
    """A built-in family by name (``parameters`` narrow its ranges) or a user expression."""
    from friwalk_verify.design.families import FAMILIES

    if isinstance(family, Family):
        return family
    _check_parameters(parameters)
    if not isinstance(family, str):
        raise InvalidArgument("family", family, "a family name or an expression text")
    if family in FAMILIES:
        return builtin_family(family, ranges=parameters)
    if not parameters:
        raise InvalidArgument("parameters", parameters, f"one or two named parameters with "
                              f"ranges for the expression {family!r}, e.g. a=1:2")
    return Family(name="custom", template=family, gain=None,
                  parameters=tuple(Parameter(name=k, lo=str(v[0]), hi=str(v[1]))
                                   for k, v in parameters.items()))


def _runner(client: Any) -> Callable[[Callable[..., Any], list[tuple[Any, ...]]], list[Any]]:
    """``run(fn, args)``: the results of ``fn(*a)`` for each ``a``, in order."""
    if client is None:
        return lambda fn, args: [fn(*a) for a in args]

    def run(fn: Callable[..., Any], args: list[tuple[Any, ...]]) -> list[Any]:
        futures = [client.submit(fn, *a, pure=False, retries=2) for a in args]
        return list(client.gather(futures))

    return run


def _check_grid(grid: Any, fam: Family) -> tuple[int, ...]:
    try:
        n = tuple(int(g) for g in grid)
    except (TypeError, ValueError):
        raise InvalidArgument("grid", grid, "one or two integers in [1, 12]") from None
    if len(n) != len(fam.parameters) or not all(1 <= g <= 12 for g in n) or any(
            isinstance(g, bool) for g in grid):
        raise InvalidArgument("grid", grid, f"{len(fam.parameters)} integer(s) in [1, 12], one "
                              "per parameter")
    return n


def _points(fam: Family, grid: tuple[int, ...]) -> list[dict[str, str]]:
    axes = [p.grid(n) for p, n in zip(fam.parameters, grid, strict=True)]
    if len(axes) == 1:
        return [{fam.parameters[0].name: v} for v in axes[0]]
    return [{fam.parameters[0].name: a, fam.parameters[1].name: b}
            for a in axes[0] for b in axes[1]]


def _reason(feasibility: str, cl: dict[str, Any], band: dict[str, Any] | None,
            req: DesignRequirements) -> str:
    if cl["status"] == "refuted":
        return "closed loop refuted: " + str((cl.get("counterexample") or {}).get("kind", ""))
    if cl["status"] != "proved":
        head = "infeasible (|u_eq| > 1 on the reach region); " if \
            feasibility == "proved infeasible" else ""
        return head + "closed loop not proved (inconclusive)"
    if band is None or band["status"] != "proved":
        why = "" if band is None else f"{band['status']}: {str(band['detail']).split(';')[0]}"
        return f"band not certified ({why})"
    width = float(band["band"]["l_m"])
    if width > req.band_limit:
        return f"band over the limit ({width * 100:.3g} cm > {req.band_limit * 100:g} cm)"
    return ""


def _objective(objective: str, cl: dict[str, Any], band: dict[str, Any] | None,
               req: DesignRequirements) -> float | None:
    if cl["status"] != "proved":
        return None
    if objective == "band":
        if band is None or band["status"] != "proved":
            return None
        return float(band["band"]["l_m"])
    return req.seconds(cl["ball_time_bound"])


def _closest(members: list[Member], req: DesignRequirements) -> int | None:
    """Fewest, then smallest misses: band over the limit by least, then band not certified,
    then not proved (feasible before infeasible), then refuted."""
    def rank(m: Member) -> tuple[float, float, int]:
        if m.status == "proved" and m.band_m is not None:
            return (0, m.band_m - req.band_limit, m.index)
        if m.status == "proved":
            return (1, 0.0, m.index)
        if m.status == "inconclusive":
            return (2 if m.feasibility != "proved infeasible" else 3, 0.0, m.index)
        return (4, 0.0, m.index)
    return min(members, key=rank).index if members else None


def design(family: str | Family = "tanh", requirements: DesignRequirements | None = None, *,
           parameters: dict[str, tuple[str, str]] | None = None,
           objective: str = "ball_time", grid: tuple[int, ...] | None = None,
           reference: str | None = "pi/2*tanh(l)",
           effort: int = DEFAULT_EFFORT,
           all_bands: bool = False, scheduler: str | None = None, workers: int | None = None,
           client: Any = None, in_process: bool = False) -> DesignResult:
    r"""The best certified member of ``family`` for ``requirements`` (module docstring).

    Parameters
    ----------
    family : str or Family
        ``"tanh"``, ``"atan"``, ``"saturation"``, or an expression in ``l`` and the
        ``parameters`` (e.g. ``"a*tanh(b*l)"`` with ``{"a": ("1", "pi/2"), "b": ("1", "2")}``).
    requirements : DesignRequirements
        The walker and its requirements (default: the paper's walker, no disturbance).
    parameters : dict of str to (str, str)
        Ranges of the named parameters (constant expressions); for a built-in family, narrows
        the default ranges.
    objective : str
        ``"ball_time"`` (default) or ``"band"`` (:data:`~.result.OBJECTIVES`).
    grid : tuple of int
        Points per parameter (default :data:`DEFAULT_GRID`: 3 x 4, plus the member at ``k*``
        of each line; 4 for a one-parameter family).
    reference : str or None
        A δ certified the same way, for comparison (default the paper's ``pi/2*tanh(l)``).
    effort : int
        Work budget (arc enclosures) of the closed-loop box cover per member.
    all_bands : bool
        Certify the band of every proved member (a full lower panel of the figure); by default
        only those at least as good as the chosen one (the others cannot be chosen).
    scheduler, workers, client
        The Dask engine: an existing scheduler, the workers of a local cluster (default: the
        cores), or a client.  ``in_process=True`` runs everything here, one after the other.

    Returns
    -------
    DesignResult
    """
    from friwalk_verify.sweep.engine import open_client

    start = time.perf_counter()
    req = requirements if requirements is not None else DesignRequirements()
    if not isinstance(req, DesignRequirements):
        raise InvalidArgument("requirements", req, "a DesignRequirements")
    fam = make_family(family, parameters)
    n = _check_grid(DEFAULT_GRID[-len(fam.parameters):] if grid is None else grid, fam)
    if objective not in OBJECTIVES:
        raise InvalidArgument("objective", objective, f"one of {sorted(OBJECTIVES)}")
    if isinstance(effort, bool) or not isinstance(effort, int) or \
            not 0 <= effort <= 100_000:
        raise InvalidArgument("effort", effort, "an integer in [0, 100000]")
    if reference is not None:
        from friwalk_verify.model.expression import parse_expression

        parse_expression(reference)
    check_flag("all_bands", all_bands)
    check_flag("in_process", in_process)
    if in_process and (client is not None or scheduler is not None or workers is not None):
        raise InvalidArgument("in_process", in_process, "no scheduler, workers or client")
    if client is not None or in_process:
        return _search(fam, req, n, objective, reference, effort, all_bands, client,
                       start)
    with open_client(scheduler=scheduler, workers=workers) as own:
        return _search(fam, req, n, objective, reference, effort, all_bands, own,
                       start)


def _search(fam: Family, req: DesignRequirements, n: tuple[int, ...], objective: str,
            reference: str | None, cover: int, all_bands: bool, client: Any,
            start: float) -> DesignResult:
    run = _runner(client)
    points = _points(fam, n)
    gains: dict[str, Any] = {}
    if fam.gain is not None:
        gain = fam.parameter(fam.gain)
        others = [p for p in fam.parameters if p.name != fam.gain]
        keys = list(dict.fromkeys(tuple((p.name, pt[p.name]) for p in others)
                                  for pt in points))
        units = [fam.member_text({**dict(k), fam.gain: "1"}) for k in keys]
        brackets = run(gain_task, [(u, req) for u in units])
        lo, hi = gain.bounds
        extra = []
        for k, b in zip(keys, brackets, strict=True):
            label = ",".join(f"{a}={v}" for a, v in k) or "-"
            gains[label] = b
            if b["status"] == "proved" and lo < b["k_feasible"] < hi:
                kstar = _round_down(b["k_feasible"])
                pt = {**dict(k), fam.gain: value_text(kstar)}
                if pt not in points:
                    extra.append(pt)
        points = sorted(points + extra,
                        key=lambda pt: [_number(pt[p.name]) for p in fam.parameters])
    texts = [fam.member_text(pt) for pt in points]
    if fam.gain is None:  # no monotone structure: each member's own feasibility certificate
        feas = [_own_feasibility(b) for b in run(gain_task, [(t, req) for t in texts])]
    else:
        feas = [_feasibility(fam, pt, gains) for pt in points]
    every = texts + ([reference] if reference is not None else [])
    loops = run(closed_loop_task, [(t, req, cover) for t in every])
    proved = [i for i, c in enumerate(loops) if c["status"] == "proved"]
    ref_i = len(points) if reference is not None else None
    bands = _bands(run, every, loops, proved, ref_i, req, objective, all_bands)
    members = []
    for i, text in enumerate(every):
        pt = points[i] if i < len(points) else {}
        f = feas[i] if i < len(points) else "undecided"
        cl, band = loops[i], bands.get(i)
        reason = _reason(f, cl, band, req)
        if cl["status"] == "proved" and band is None:
            reason = NOT_NEEDED
        members.append(Member(index=i, values=pt, numbers={k: _number(v) for k, v in pt.items()},
                              delta=text, feasibility=f, closed_loop=cl, band=band,
                              objective=_objective(objective, cl, band, req),
                              accepted=not reason, reason=reason))
    ref = members.pop() if reference is not None else None
    accepted = [m for m in members if m.accepted and m.objective is not None]
    chosen = min(accepted, key=lambda m: (m.objective, m.index)).index if accepted else None
    search = (f"gain {fam.gain}: largest feasible value bracketed by bisection on certificates "
              "(feasibility is monotone in a gain: proved); objective and band not assumed "
              "monotone: the closed loop of every grid member is certified, the band of each "
              "member that could be chosen" if fam.gain else
              "grid only: no monotonicity is proved for a user's expression; the closed loop "
              "of every grid member is certified, the band of each member that could be chosen")
    return DesignResult(family=fam.to_dict(), requirements=req, objective=objective,
                        members=tuple(members), gains=gains, chosen=chosen,
                        closest=None if chosen is not None else _closest(members, req),
                        reference=ref, search=search,
                        budget={"grid": list(n), "effort": cover,
                                "all_bands": all_bands or objective == "band"},
                        workers=0 if client is None else len(
                            client.scheduler_info().get("workers", {})),
                        elapsed_s=time.perf_counter() - start)


def _bands(run: Any, texts: list[str], loops: list[dict[str, Any]], proved: list[int],
           ref_i: int | None, req: DesignRequirements, objective: str, all_bands: bool
           ) -> dict[int, dict[str, Any]]:
    """Band certificates of the proved members: all of them (``all_bands``, or the band
    objective), else in rounds of :data:`BAND_ROUND` in objective order until one is accepted
    (the members after it cannot be chosen).  The round size does not depend on the number of
    workers, so neither does the answer."""
    members = [i for i in proved if i != ref_i]
    order = sorted(members, key=lambda i: (req.seconds(loops[i]["ball_time_bound"]) or
                                           math.inf, i))
    todo = [ref_i] if ref_i in proved else []
    found: dict[int, dict[str, Any]] = {}
    step = len(order) if all_bands or objective == "band" else BAND_ROUND
    while order or todo:
        batch, order = order[:step], order[step:]
        done = run(band_task, [(texts[i], req) for i in batch + todo])
        found.update(zip(batch + todo, done, strict=True))
        todo = []
        if any(not _reason("", loops[i], found[i], req) for i in batch):
            break
    return found


def _round_down(x: float) -> float:
    """``x`` rounded down to 4 significant digits (a feasible gain stays feasible)."""
    e = math.floor(math.log10(x)) - 3
    return math.floor(x / 10.0**e) * 10.0**e


def _own_feasibility(bracket: dict[str, Any]) -> str:
    """A member's own feasibility from its gain bracket: ``k* >= 1`` means feasible."""
    if bracket["status"] != "proved":
        return "undecided"
    return ("proved feasible" if bracket["k_feasible"] >= 1.0 else
            "proved infeasible" if bracket["k_infeasible"] <= 1.0 else "undecided")


def _number(text: str) -> float:
    from friwalk_verify.model.expression import parse_expression

    return float(parse_expression(text))


def _feasibility(fam: Family, pt: dict[str, str], gains: dict[str, Any]) -> str:
    """From the gain bracket: ``b <= k_feasible`` feasible, ``b >= k_infeasible`` infeasible."""
    if fam.gain is None:
        return "undecided"
    label = ",".join(f"{a}={v}" for a, v in pt.items() if a != fam.gain) or "-"
    b = gains.get(label)
    if b is None or b["status"] != "proved":
        return "undecided"
    k = _number(pt[fam.gain])
    return ("proved feasible" if k <= b["k_feasible"] else
            "proved infeasible" if k >= b["k_infeasible"] else "undecided")
