"""Validate JSON outputs against the schemas shipped in the package (``friwalk_verify/schemas/``).

``tests/conftest.py`` wraps every producer of the ``check``, ``simulate``, ``ci`` and
``robustness`` JSON (``VerificationReport.to_dict``, ``ProjectResult.to_dict``,
``commands.simulate.emit_json``, ``RobustnessReport.to_dict``) so
that each JSON the test suite produces in-process is validated; ``tests/test_json_schema.py``
validates the CLI's own output too.
"""

from __future__ import annotations

import functools
import json
from typing import Any

from friwalk_verify.outcomes import json_schema

KINDS = ("check", "simulate", "ci", "design", "robustness")


@functools.cache
def validator(kind: str) -> Any:
    """A ``jsonschema`` validator of ``friwalk_verify/schemas/<kind>.json`` (checked first)."""
    import jsonschema
    from referencing import Registry, Resource

    schema = json.loads(json_schema(kind))
    cls = jsonschema.validators.validator_for(schema)
    cls.check_schema(schema)
    # a schema may $ref another one by its $id (design.json uses check.json's closed_loop)
    from friwalk_verify.outcomes import SCHEMA_NAMES

    others = [json.loads(json_schema(name)) for name in SCHEMA_NAMES]
    registry = Registry().with_resources(
        (s["$id"], Resource.from_contents(s)) for s in others if "$id" in s)
    return cls(schema, registry=registry)


def validate(kind: str, data: Any) -> Any:
    """Raise ``jsonschema.ValidationError`` unless ``data`` (after a JSON round trip) fits."""
    plain = json.loads(json.dumps(data, allow_nan=False))
    validator(kind).validate(plain)
    return data
