r"""The sweep file: a δ family, controller settings and seeded initial states, validated at load.

A sweep is written in TOML::

    delta = "pi/2*tanh(k*l)"      # delta(l_tilde) in l and the parameters below
    check = false                 # also run the certificates of `check` once per delta

    [parameters]                  # each a number or a list of numbers (the grid's axes)
    k = [0.5, 1.0, 1.5]

    [controller]
    mode = "sampled"              # or "exact" (then no rate)
    rate = [20.0, 50.0]           # controller rate(s) in Hz (zero-order hold)
    speed = [0.5]                 # walking speed(s) in m/s (walker.speed of the cell)
    max_time = 60.0               # optional normalised time limit of every run

    [states]
    count = 4000                  # initial states per cell
    block = 1000                  # states per chunk (the unit of work and of resumption)
    l_range = [-10.0, 10.0]       # l_tilde drawn uniformly from this interval
    theta_range = [-3.14159, 3.14159]  # optional, default [-pi, pi)
    seed = 0

    [walker]                      # optional: any field of conventions.WalkerParameters
    axle_length = 0.6

    [plot]
    x = "k"                       # optional: the swept parameter on the figures' x axis

The δ text is never evaluated: each parameter name is replaced, token by token, by its value
written as a decimal number in parentheses, and the result goes through the allow-list parser
(:func:`friwalk_verify.model.expression.parse_expression`) for every combination at load.

A ``delay`` key in ``[controller]`` is refused: the sampled semantics
(:mod:`friwalk_verify.hybrid.sampled`) has no actuation delay.  Every unknown key and bad value
raises a :class:`~friwalk_verify.toml_config.ConfigError` naming file, line, key and value.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Final

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.outcomes import Serialised
from friwalk_verify.toml_config import (
    TomlChecker,
    parse_toml,
    read_toml_text,
)

__all__ = ["SweepConfig", "load_sweep", "loads_sweep", "substitute", "MAX_CELLS", "MAX_COUNT",
           "STAT_COLUMNS", "CHECK_COLUMNS"]

#: Largest grid (cells) and largest number of states per cell a sweep file may ask for.
MAX_CELLS: Final[int] = 10_000
MAX_COUNT: Final[int] = 100_000_000
_MODES: Final = ("sampled", "exact")
_Q: Final = ("q50", "q90", "q99")
#: The statistics columns of a sweep's table (:mod:`friwalk_verify.sweep.result`), after one
#: column per δ parameter; a parameter may not take one of these names.
STAT_COLUMNS: Final[tuple[str, ...]] = (
    ("cell", "rate_hz", "speed_mps", "mode", "n", "converged", "converged_fraction")
    + tuple(f"time_s_{q}" for q in _Q) + ("time_s_max",)
    + tuple(f"length_m_{q}" for q in _Q) + ("length_m_max",)
    + ("switches_mean", "switches_max", "band_l_max", "band_theta_max",
       "switch_rate_hz_mean", "switch_rate_hz_max", "turn_demand_max")
)
#: The columns added by ``check = true``.
CHECK_COLUMNS: Final[tuple[str, ...]] = ("check_verdict", "check_feasible", "turn_demand_bound")
_RESERVED: Final = ("l", "pi", "E")
#: The token grammar of the expression parser (numbers before names, so ``1e5`` stays whole).
_TOKEN: Final = re.compile(r"(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)"
                           r"|(?P<name>[A-Za-z_][A-Za-z_0-9]*)|(?P<other>.)", re.DOTALL)


def substitute(template: str, values: Mapping[str, float]) -> str:
    """Replace each parameter name of ``template`` by its value, as ``(number)``.

    Only whole name tokens are replaced (``k`` in ``tanh(k*l)``, not in ``kk`` or ``1e5``);
    the result is text for the allow-list parser, never for ``eval``.

    Examples
    --------
    >>> substitute("pi/2*tanh(k*l) + kk", {"k": -0.5})
    'pi/2*tanh((-0.5)*l) + kk'
    """
    out = []
    for m in _TOKEN.finditer(template):
        name = m.group("name")
        out.append(f"({float(values[name])!r})" if name in values else m.group())
    return "".join(out)


def _names(template: str) -> set[str]:
    return {m.group("name") for m in _TOKEN.finditer(template) if m.group("name")}


@dataclass(frozen=True, kw_only=True)
class SweepConfig(Serialised):
    """A validated sweep file (see the module docstring for the keys and their units).

    Attributes
    ----------
    source : str
        The file it was read from (for messages; not part of :meth:`digest`).
    delta : str
        The δ family, in ``l`` and the names of ``parameters``.
    parameters : tuple of (str, tuple of float)
        Each parameter's values, in file order (the grid's slowest axes first).
    mode : str
        ``"sampled"`` or ``"exact"``.
    rates : tuple of float
        Controller rates in Hz (``(nan,)`` in exact mode: one unused value).
    speeds : tuple of float
        Walking speeds in m/s.
    max_time : float or None
        Normalised time limit of each run (``None``: 200 exact, ``40 + 2 max|l|`` sampled,
        fixed over the whole sweep so that a run does not depend on its chunk).
    count, block, seed : int
        States per cell, states per chunk, and the sweep seed.
    l_range, theta_range : (float, float)
        Box of the uniformly drawn initial states ``(l_tilde, theta_tilde)``.
    check : bool
        Also run :func:`friwalk_verify.verify` (certificates, no simulation) once per δ.
    walker : WalkerParameters
        The walker of every cell (its ``speed`` is replaced by the cell's).
    x : str
        The swept quantity on the figures' x axis: a parameter, ``"rate"`` or ``"speed"``.
    """

    source: str
    delta: str
    parameters: tuple[tuple[str, tuple[float, ...]], ...]
    mode: str
    rates: tuple[float, ...]
    speeds: tuple[float, ...]
    max_time: float | None
    count: int
    block: int
    seed: int
    l_range: tuple[float, float]
    theta_range: tuple[float, float]
    check: bool
    walker: WalkerParameters
    x: str

    @property
    def _parameters_json(self) -> dict[str, list[float]]:
        """``parameters`` as a mapping name -> values (the ``parameters`` key of the JSON)."""
        return {k: list(v) for k, v in self.parameters}

    #: Everything that determines the results (not ``source``): the JSON that :meth:`digest`
    #: hashes.
    JSON_FIELDS = ("delta", "_parameters_json", "mode", "rates", "speeds", "max_time", "count",
                   "block", "seed", "l_range", "theta_range", "check", "walker", "x")
    JSON_KEYS = {"_parameters_json": "parameters"}

    def digest(self) -> str:
        """SHA-256 of :meth:`to_dict` as canonical JSON: the identity of a sweep's chunks."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()


class _Checker(TomlChecker):
    def values(self, path: tuple[Any, ...], value: Any, **kw: Any) -> tuple[float, ...]:
        items = value if isinstance(value, list) else [value]
        if not items:
            raise self.fail(path, value, "a number or a non-empty list of numbers")
        out = tuple(self.number(path + ((i,) if isinstance(value, list) else ()), v, **kw)
                    for i, v in enumerate(items))
        if len(set(out)) != len(out):
            raise self.fail(path, value, "distinct values")
        return out

    def parameters(self, template: str, value: Any) -> tuple[tuple[str, tuple[float, ...]], ...]:
        from friwalk_verify.model.expression import FUNCTIONS

        table = self.table(("parameters",), value, tuple(value) if isinstance(value, Mapping)
                           else ())
        out = []
        for name, item in table.items():
            if not re.fullmatch(r"[A-Za-z_][A-Za-z_0-9]*", name) or name in _RESERVED \
                    or name in FUNCTIONS or name in STAT_COLUMNS + CHECK_COLUMNS:
                raise self.fail(("parameters", name), item,
                                "a parameter name that is an identifier other than l, pi, E, "
                                "the parser's function names and the table's columns")
            if name not in _names(template):
                raise self.fail(("parameters", name), item, f"a name used in delta={template!r}")
            out.append((name, self.values(("parameters", name), item)))
        return tuple(out)

    def delta(self, template: Any, params: tuple[tuple[str, tuple[float, ...]], ...]) -> str:
        import itertools

        from friwalk_verify.model.expression import parse_expression

        names = [n for n, _ in params]
        for combo in itertools.product(*(v for _, v in params)):
            values = dict(zip(names, combo, strict=True))
            try:
                expr = parse_expression(substitute(template, values))
            except InvalidArgument as exc:
                where = f" with {values}" if values else ""
                raise self.fail(("delta",), template, f"an expression in l and the "
                                f"[parameters]{where} ({exc.value!r}: {exc.expected})") from None
            if not expr.free_symbols:
                raise self.fail(("delta",), template, "an expression that depends on l")
        return template

    def controller(self, value: Any) -> tuple[str, tuple[float, ...], tuple[float, ...],
                                              float | None]:
        table = self.table(("controller",), value, ("mode", "rate", "speed", "max_time",
                                                    "delay"))
        if "delay" in table:
            raise self.fail(("controller", "delay"), table["delay"],
                            "no delay key: the sampled semantics (hybrid/sampled.py) has no "
                            "actuation delay, so a delay cannot be swept")
        mode = table.get("mode", "sampled")
        if mode not in _MODES:
            raise self.fail(("controller", "mode"), mode, "'sampled' or 'exact'")
        if mode == "exact":
            if "rate" in table:
                raise self.fail(("controller", "rate"), table["rate"],
                                "no rate in exact mode (the rate is of the sampled semantics)")
            rates: tuple[float, ...] = (math.nan,)
        else:
            rates = self.values(("controller", "rate"), table.get("rate", 50.0), low=0.0,
                                strict_low=True)
        speeds = self.values(("controller", "speed"), table.get("speed", 0.5), nonzero=True)
        max_time = None
        if "max_time" in table:
            max_time = self.number(("controller", "max_time"), table["max_time"], low=0.0,
                                   strict_low=True)
        return mode, rates, speeds, max_time

    def sweep(self, data: Any) -> SweepConfig:
        table = self.table((), data, ("delta", "check", "parameters", "controller", "states",
                                      "walker", "plot"))
        template = table.get("delta")
        if not isinstance(template, str):
            raise self.fail(("delta",), template, "an expression in l, as a string")
        params = self.parameters(template, table.get("parameters", {}))
        self.delta(template, params)
        check = table.get("check", False)
        if not isinstance(check, bool):
            raise self.fail(("check",), check, "true or false")
        mode, rates, speeds, max_time = self.controller(table.get("controller", {}))
        states = self.table(("states",), table.get("states", {}),
                            ("count", "block", "l_range", "theta_range", "seed"))
        count = self.integer(("states", "count"), states.get("count", 1000), 1, MAX_COUNT)
        block = self.integer(("states", "block"), states.get("block", min(count, 10_000)), 1,
                             1_000_000)
        seed = self.integer(("states", "seed"), states.get("seed", 0), 0, 2**63 - 1)
        l_range = self.interval(("states", "l_range"), states.get("l_range", [-10.0, 10.0]))
        theta_range = (self.interval(("states", "theta_range"), states["theta_range"])
                       if "theta_range" in states else (-math.pi, math.pi))
        cells = math.prod(len(v) for _, v in params) * len(rates) * len(speeds)
        if cells > MAX_CELLS:
            raise self.fail(("parameters",), cells, f"a grid of at most {MAX_CELLS} cells")
        walker = self.walker(table.get("walker", {}))
        plot = self.table(("plot",), table.get("plot", {}), ("x",))
        axes = [n for n, _ in params] + (["rate"] if mode == "sampled" else []) + ["speed"]
        x = plot.get("x", axes[0])
        if x not in axes:
            raise self.fail(("plot", "x"), x, f"one of {', '.join(axes)}")
        return SweepConfig(source=self.source, delta=template, parameters=params, mode=mode,
                           rates=rates, speeds=speeds, max_time=max_time, count=count,
                           block=block, seed=seed, l_range=l_range, theta_range=theta_range,
                           check=check, walker=walker, x=x)


def loads_sweep(text: str, *, source: str = "<string>") -> SweepConfig:
    """Validate a sweep file given as text (``source`` names it in messages).

    Raises
    ------
    ConfigError
        Invalid TOML, an unknown key or a bad value, as ``file:line: key=value: expected ...``.

    Examples
    --------
    >>> cfg = loads_sweep('delta = "pi/2*tanh(k*l)"\\n[parameters]\\nk = [0.5, 1.0]\\n')
    >>> cfg.parameters, cfg.mode, cfg.rates
    ((('k', (0.5, 1.0)),), 'sampled', (50.0,))
    >>> loads_sweep('delta = "tanh(l)"\\n[controller]\\ndelay = 0.1\\n')
    Traceback (most recent call last):
    ...
    friwalk_verify.toml_config.ConfigError: <string>:3: controller.delay=0.1: expected no ...
    """
    data, lines = parse_toml(text, source=source)
    return _Checker(source, lines).sweep(data)


def load_sweep(path: str | os.PathLike[str]) -> SweepConfig:
    """Read and validate a sweep file (see :func:`loads_sweep`)."""
    return loads_sweep(read_toml_text(path), source=str(Path(path)))
