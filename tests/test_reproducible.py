"""numpy's dispatch limited to its baseline (issue 19, item 3): the switch ``.ci/run`` uses.

``tools/npy_baseline.py`` names every dispatch target above the baseline that this CPU
supports; with ``NPY_DISABLE_CPU_FEATURES`` set to it numpy must report each of them off, and
``.ci/run`` reruns the reproducibility-sensitive tests that way.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TOOL = ROOT / "tools" / "npy_baseline.py"
PROBE = ("import json\ntry:\n    from numpy._core import _multiarray_umath as m\n"
         "except ImportError:\n    from numpy.core import _multiarray_umath as m\n"
         "print(json.dumps({'features': m.__cpu_features__, 'baseline': m.__cpu_baseline__, "
         "'dispatch': m.__cpu_dispatch__}))")


def _python(code_or_file: list[str], **env: str) -> str:
    environ = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    return subprocess.run([sys.executable, *code_or_file], env={**environ, **env}, check=True,
                          capture_output=True, text=True, timeout=120).stdout


def test_the_tool_names_this_cpus_features_above_the_baseline() -> None:
    native = json.loads(_python(["-c", PROBE]))
    listed = _python([str(TOOL)]).split()
    assert listed == [f for f in native["dispatch"]
                      if native["features"].get(f) and f not in native["baseline"]]
    assert not set(listed) & set(native["baseline"])


def test_with_the_variable_set_numpy_runs_only_the_baseline() -> None:
    listed = _python([str(TOOL)]).split()
    limited = json.loads(_python(["-c", PROBE], NPY_DISABLE_CPU_FEATURES=" ".join(listed)))
    assert [f for f in listed if limited["features"][f]] == []
    assert all(limited["features"][f] for f in limited["baseline"])  # the baseline stays on
    # and the tool, run under the variable, has nothing left to disable
    assert _python([str(TOOL)], NPY_DISABLE_CPU_FEATURES=" ".join(listed)).split() == []


def test_ci_reruns_the_sensitive_tests_with_the_limited_dispatch() -> None:
    script = (ROOT / ".ci" / "run").read_text()
    assert 'NPY_DISABLE_CPU_FEATURES="${features}"' in script
    assert "tools/npy_baseline.py" in script
    for name in ("test_readme_blocks.py", "test_derivations_proofs.py", "test_figures_output.py"):
        assert f"tests/{name}" in script and (ROOT / "tests" / name).exists()
    assert script.index("make test") < script.index("NPY_DISABLE_CPU_FEATURES=")
