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

from friwalk_verify._lazy import by_module, lazy_exports

_EXPORTS = by_module({
    ".config": ("ConfigError", "find_project_file", "load_project", "loads_project"),
    ".project": ("Requirement", "Candidate", "ProjectConfig", "PROPERTIES"),
    ".junit": ("to_junit_xml", "write_junit"),
    ".results": ("PropertyResult", "CandidateResult", "ProjectResult"),
    ".properties": ("evaluate_candidate", "evaluate_project"),
    ".toml_lines": ("KeyLines", "dotted_key"),
})

__all__ = sorted(_EXPORTS)
__getattr__ = lazy_exports(__name__, _EXPORTS)
