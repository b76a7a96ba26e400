"""Validate JSON outputs against the published schemas in ``docs/schema/``.

``tests/conftest.py`` wraps every producer of the ``check``, ``simulate``, ``ci`` and
``robustness`` JSON (``VerificationReport.to_dict``, ``ProjectResult.to_dict``,
``commands.simulate.emit_json``, ``RobustnessReport.to_dict``) so
that each JSON the test suite produces in-process is validated; ``tests/test_json_schema.py``
validates the CLI's own output too.
"""

from __future__ import annotations

import functools
import json
from pathlib import Path
from typing import Any

SCHEMA_DIR = Path(__file__).resolve().parent.parent / "docs" / "schema"
KINDS = ("check", "simulate", "ci", "robustness")


@functools.cache
def validator(kind: str) -> Any:
    """A ``jsonschema`` validator of ``docs/schema/<kind>.json`` (the schema checked first)."""
    import jsonschema

    schema = json.loads((SCHEMA_DIR / f"{kind}.json").read_text(encoding="utf-8"))
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    return cls(schema)


def validate(kind: str, data: Any) -> Any:
    """Raise ``jsonschema.ValidationError`` unless ``data`` (after a JSON round trip) fits."""
    plain = json.loads(json.dumps(data, allow_nan=False))
    validator(kind).validate(plain)
    return data
