r"""The project file: δ candidates and the properties a team's CI requires of each.

A project keeps its configuration either in ``friwalk.toml`` (top level) or in the
``[tool.friwalk-verify]`` table of its ``pyproject.toml``::

    seed = 0                       # default seed of the sampled properties
    samples = 64                   # default sample size of the sampled properties

    [walker]                       # any field of conventions.WalkerParameters
    axle_length = 0.6
    speed = 0.5

    [[candidate]]
    name = "paper"
    delta = "pi/2*tanh(l)"         # delta(l_tilde); the walker is steered to theta_tilde = -delta
    domain = [-10.0, 10.0]         # l_tilde interval the claims are made on
    curvature = 0.2                # optional: path curvature bound |c| <= 0.2 1/m
    expect = "pass"                # or "fail": expected to fail (strict, like pytest xfail)
    require.verified = true
    require.feasible = true
    require.turn_demand_margin = 0.1                         # 1 - max |u_eq| >= 0.1
    require.converged_fraction = { min = 0.99, samples = 64, seed = 1 }
    require.switching_rate = { max = 40.0, sample_rate = 50.0, samples = 8 }
    require.length_ratio = { max = 2.0, samples = 16, timeout = 60 }
    require.band_within = { max = 0.006, rate = 50.0 }       # band |l| <= 6 mm between samples
    require.tolerates_delay = { min = 0.04, rate = 50.0, band_limit = 0.02 }  # s
    require.tolerates_speed = { min = 1.0, rate = 50.0, band_limit = 0.02 }   # m/s
    require.tolerates_curvature = { min = 0.5, rate = 50.0, band_limit = 0.02 }  # 1/m
    require.min_rate = { max = 20.0, band_limit = 0.02 }     # band certified at 20 Hz
    timeout = 120                  # optional: seconds per property (a table's own wins)

The file is read with :mod:`tomllib`; every unknown key and every bad value raises a
:class:`ConfigError` (an :class:`~friwalk_verify.errors.InvalidArgument`) whose message names
the file, the line, the key and the value.  :mod:`tomllib` gives no line numbers, so
:class:`~friwalk_verify.toml_config.KeyLines` scans the text once more and maps every key
path to its line.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any, Final

from friwalk_verify.check.gain import DOMAIN_LIMIT
from friwalk_verify.ci.config_file import (  # noqa: F401 (find_project_file: re-exported)
    ConfigError,
    find_project_file,
    read_project_text,
)
from friwalk_verify.ci.project import (  # noqa: F401 (Candidate, ProjectConfig: re-exported)
    BAND_KEYS,
    BOOLEAN_PROPERTIES,
    LOWER_BOUNDED,
    PROPERTIES,
    SAMPLED_PROPERTIES,
    Candidate,
    ProjectConfig,
    Requirement,
)
from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument
from friwalk_verify.model.approach_function import ApproachFunction
from friwalk_verify.toml_config import TomlChecker, parse_toml

__all__ = [
    "ConfigError",
    "find_project_file",
    "load_project",
    "loads_project",
]

_PYPROJECT_TABLE: Final = ("tool", "friwalk-verify")
_DEFAULT_SAMPLES: Final = 64
_MAX_SAMPLES: Final = 100_000
_MAX_ABS_DOMAIN: Final = DOMAIN_LIMIT  # what verify accepts (check.gain)
_MAX_SAMPLE_RATE: Final = 1e3  # Hz, as the simulator (hybrid.dispatch.MAX_SAMPLE_RATE)
_MAX_SIM_L: Final = 1e3  # as the simulator (hybrid.dispatch.MAX_ABS_L)
_MAX_TIMEOUT: Final = 86_400.0  # s, as friwalk_verify.budget.MAX_TIMEOUT


class _Checker(TomlChecker):
    """Turns the parsed mapping into the data model; every error carries file and line."""

    def requirement(self, path: tuple[Any, ...], name: str, value: Any, *, domain: tuple,
                    seed: int, samples: int) -> Requirement | None:
        line = self.lines.line(self.root + path)
        if name in BOOLEAN_PROPERTIES:
            if not isinstance(value, bool):
                raise self.fail(path, value, "true or false")
            return Requirement(name=name, line=line) if value else None
        word = "min" if name in LOWER_BOUNDED else "max"
        sampled = name in SAMPLED_PROPERTIES
        allowed = (word, "timeout") + (("samples", "seed", "l_range", "theta_range") if sampled
                                       else ())
        if name == "switching_rate":
            allowed += ("sample_rate",)
        allowed += BAND_KEYS.get(name, ())
        spec: Mapping[str, Any] = value if isinstance(value, Mapping) else {word: value}
        if isinstance(value, Mapping):
            self.table(path, value, allowed)
            if word not in value:
                raise self.fail(path, dict(value), f"a table with the bound '{word}'")
        at = path + (word,) if isinstance(value, Mapping) else path
        if name == "tolerates_speed":  # a top walking speed in m/s
            bound = self.number(at, spec[word], low=0.0, strict_low=True, high=5.0)
        elif name in LOWER_BOUNDED:  # a margin, a fraction, a delay in s or a curvature in 1/m
            bound = self.number(at, spec[word], low=0.0, high=1.0)
        else:
            bound = self.number(at, spec[word], low=0.0, strict_low=True)
        timeout = (self.seconds(path + ("timeout",), spec["timeout"]) if "timeout" in spec
                   else None)
        if name in BAND_KEYS:
            rate = self.number(path + ("rate",), spec.get("rate", 50.0), low=0.0,
                               strict_low=True, high=1000.0)
            limit = self.number(path + ("band_limit",), spec.get("band_limit", 0.02), low=0.0,
                                strict_low=True, high=0.15)
            if name == "min_rate" and bound > 1000.0:
                raise self.fail(at, bound, "a rate in (0, 1000] Hz")
            if name == "band_within" and bound > 0.15:
                raise self.fail(at, bound, "a lateral band in (0, 0.15] m")
            if name == "tolerates_delay" and bound * rate >= 7:
                raise self.fail(at, bound, f"a delay below 7 samples = {7 / rate:g} s")
            return Requirement(name=name, bound=bound, sample_rate=rate, band_limit=limit,
                               line=line, timeout=timeout)
        if name not in SAMPLED_PROPERTIES:
            return Requirement(name=name, bound=bound, line=line, timeout=timeout)
        n = self.integer(path + ("samples",), spec.get("samples", samples), low=1,
                         high=_MAX_SAMPLES)
        s = self.integer(path + ("seed",), spec.get("seed", seed), low=0)
        sample_rate = None
        if name == "switching_rate":
            sample_rate = self.number(path + ("sample_rate",), spec.get("sample_rate", 50.0),
                                      low=0.0, strict_low=True, high=_MAX_SAMPLE_RATE)
        l_range = (self.interval(path + ("l_range",), spec["l_range"]) if "l_range" in spec
                   else domain)
        if max(abs(l_range[0]), abs(l_range[1])) > _MAX_SIM_L:  # the simulator's limit
            at_l = path + ("l_range",) if "l_range" in spec else path
            raise self.fail(at_l, list(l_range), f"initial |l| <= {_MAX_SIM_L:g} for a simulated "
                            "property (give l_range, or a smaller domain)")
        theta_range = (self.interval(path + ("theta_range",), spec["theta_range"])
                       if "theta_range" in spec else (-math.pi, math.pi))
        return Requirement(name=name, bound=bound, samples=n, seed=s, sample_rate=sample_rate,
                           l_range=l_range, theta_range=theta_range, line=line,
                           timeout=timeout)

    def seconds(self, path: tuple[Any, ...], value: Any) -> float:
        """A time budget: a number of seconds in (0, 86400]."""
        return self.number(path, value, low=0.0, strict_low=True, high=_MAX_TIMEOUT)

    def candidate(self, index: int, value: Any, *, seed: int, samples: int,
                  params: WalkerParameters) -> Candidate:
        path: tuple[Any, ...] = ("candidate", index)
        table = self.table(path, value, ("name", "delta", "domain", "curvature", "expect",
                                         "require", "timeout"))
        for key in ("name", "delta", "require"):
            if key not in table:
                raise self.fail(path, table.get("name", f"<candidate {index}>"),
                                f"a [[candidate]] table with '{key}'")
        name = table["name"]
        if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9_.+-]+", name):
            raise self.fail(path + ("name",), name, "a name of letters, digits and _ . + -")
        text = table["delta"]
        if not isinstance(text, str):
            raise self.fail(path + ("delta",), text, "an expression in l, as a string")
        try:
            delta = ApproachFunction.parse(text)
        except InvalidArgument as exc:
            raise self.fail(path + ("delta",), text, f"a valid expression in l ({exc})") from None
        domain = (self.interval(path + ("domain",), table["domain"]) if "domain" in table
                  else (-10.0, 10.0))
        reach = max(abs(domain[0]), abs(domain[1]))
        if reach > _MAX_ABS_DOMAIN:  # what verify accepts: reported here, with the line
            raise self.fail(path + ("domain",), list(domain),
                            f"|low|, |high| <= {_MAX_ABS_DOMAIN:g} (normalised l)")
        curvature = None
        if "curvature" in table:
            curvature = self.number(path + ("curvature",), table["curvature"], low=0.0)
            if curvature * params.turning_radius * reach >= 1.0:  # 1 - kappa l = 0 inside
                raise self.fail(path + ("curvature",), curvature,
                                f"a curvature with curvature*R*max|l| < 1 on the domain "
                                f"[{domain[0]:g}, {domain[1]:g}] (R = {params.turning_radius:g} m)")
        expect = table.get("expect", "pass")
        if expect not in ("pass", "fail"):
            raise self.fail(path + ("expect",), expect, "'pass' or 'fail'")
        require = self.table(path + ("require",), table["require"], PROPERTIES)
        reqs = []
        for prop in PROPERTIES:
            if prop in require:
                req = self.requirement(path + ("require", prop), prop, require[prop],
                                       domain=domain, seed=seed, samples=samples)
                if req is not None:
                    if req.timeout is None and "timeout" in table:  # the candidate's budget
                        req = replace(req, timeout=self.seconds(path + ("timeout",),
                                                                table["timeout"]))
                    reqs.append(req)
        if not reqs:
            raise self.fail(path + ("require",), dict(require), "at least one required property")
        return Candidate(name=name, delta=delta, domain=domain, curvature=curvature,
                         expect=expect, requirements=tuple(reqs),
                         line=self.lines.line(self.root + path))

    def project(self, data: Any) -> ProjectConfig:
        table = self.table((), data, ("seed", "samples", "walker", "candidate"))
        seed = self.integer(("seed",), table.get("seed", 0), low=0)
        samples = self.integer(("samples",), table.get("samples", _DEFAULT_SAMPLES), low=1,
                               high=_MAX_SAMPLES)
        params = self.walker(table.get("walker", {}))
        raw = table.get("candidate")
        if not isinstance(raw, list) or not raw:
            raise self.fail(("candidate",), raw, "one or more [[candidate]] tables")
        candidates = tuple(self.candidate(i, c, seed=seed, samples=samples, params=params)
                           for i, c in enumerate(raw))
        seen: dict[str, int] = {}
        for i, c in enumerate(candidates):
            if c.name in seen:
                raise self.fail(("candidate", i, "name"), c.name,
                                f"a unique name (candidate[{seen[c.name]}] has it too)")
            seen[c.name] = i
        return ProjectConfig(source=self.source, params=params, seed=seed, samples=samples,
                             candidates=candidates)


def loads_project(text: str, *, source: str = "<string>", pyproject: bool = False) -> ProjectConfig:
    """Validate a project file given as text.

    Parameters
    ----------
    text : str
        TOML.
    source : str
        The file name used in messages.
    pyproject : bool
        Read the ``[tool.friwalk-verify]`` table instead of the top level.

    Raises
    ------
    ConfigError
        For invalid TOML, an unknown key or a bad value (names file, line, key and value).
    """
    data, lines = parse_toml(text, source=source)
    root: tuple[Any, ...] = ()
    if pyproject:
        root = _PYPROJECT_TABLE
        tool = data.get("tool", {})
        if not isinstance(tool, Mapping) or "friwalk-verify" not in tool:
            raise ConfigError("tool.friwalk-verify", None, "a [tool.friwalk-verify] table",
                              file=source, line=None)
        data = tool["friwalk-verify"]
    return _Checker(source, lines, root).project(data)


def load_project(path: str | Path) -> ProjectConfig:
    """Read (bounded, strict UTF-8: :func:`~friwalk_verify.ci.config_file.read_project_text`)
    and validate ``friwalk.toml``, or the ``[tool.friwalk-verify]`` table of a
    ``pyproject.toml`` (chosen by the file name)."""
    p = Path(path)
    text = read_project_text(p)
    return loads_project(text, source=str(p), pyproject=p.name == "pyproject.toml")
