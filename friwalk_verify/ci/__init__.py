"""The ci wing: the project file, its property checks and their JUnit output.

* :mod:`friwalk_verify.toml_config` (ground floor, shared with ``sweep``) -- key -> line numbers
  of a TOML file and the checks that raise ``file:line`` errors;
* :mod:`.project` -- the data model (candidates and their required properties);
* :mod:`.config` -- the project file (``friwalk.toml`` or ``[tool.friwalk-verify]``) parsed and
  validated into it;
* :mod:`.results` -- the result records (property, candidate, project);
* :mod:`.evaluators` -- one evaluator per property;
* :mod:`.properties` -- each candidate's properties evaluated, with expected failures;
* :mod:`.junit` -- the JUnit XML of a run.

Layer 8, beside ``figures`` and ``sweep``. May import: everything below it (ground floor up to
``optimal``); not ``figures``, ``sweep``, ``testing`` or ``commands``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from friwalk_verify._lazy import lazy_wing

_EXPORTS, __all__, __getattr__, __dir__ = lazy_wing(__name__, {
    ".config": ("ConfigError", "find_project_file", "load_project", "loads_project"),
    ".project": ("Requirement", "Candidate", "ProjectConfig", "PROPERTIES"),
    ".junit": ("to_junit_xml", "write_junit"),
    ".results": ("PropertyResult", "CandidateResult", "ProjectResult"),
    ".properties": ("evaluate_candidate", "evaluate_project"),
    "..toml_config": ("KeyLines", "dotted_key"),
})

if TYPE_CHECKING:  # the lazy names for type checkers (tools/type_exports.py)
    from ..toml_config import KeyLines as KeyLines
    from ..toml_config import dotted_key as dotted_key
    from .config import ConfigError as ConfigError
    from .config import find_project_file as find_project_file
    from .config import load_project as load_project
    from .config import loads_project as loads_project
    from .junit import to_junit_xml as to_junit_xml
    from .junit import write_junit as write_junit
    from .project import PROPERTIES as PROPERTIES
    from .project import Candidate as Candidate
    from .project import ProjectConfig as ProjectConfig
    from .project import Requirement as Requirement
    from .properties import evaluate_candidate as evaluate_candidate
    from .properties import evaluate_project as evaluate_project
    from .results import CandidateResult as CandidateResult
    from .results import ProjectResult as ProjectResult
    from .results import PropertyResult as PropertyResult
