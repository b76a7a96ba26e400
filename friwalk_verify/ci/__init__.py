"""The ci wing: the project file, its property checks and their JUnit output.

* :mod:`.toml_lines` -- key -> line numbers of a TOML file (for ``file:line`` errors);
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

from friwalk_verify._lazy import lazy_exports

_EXPORTS = {
    "ConfigError": ".config",
    "Requirement": ".project",
    "Candidate": ".project",
    "ProjectConfig": ".project",
    "PROPERTIES": ".project",
    "find_project_file": ".config",
    "load_project": ".config",
    "loads_project": ".config",
    "to_junit_xml": ".junit",
    "write_junit": ".junit",
    "PropertyResult": ".results",
    "CandidateResult": ".results",
    "ProjectResult": ".results",
    "evaluate_candidate": ".properties",
    "evaluate_project": ".properties",
    "KeyLines": ".toml_lines",
    "dotted_key": ".toml_lines",
}

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
