"""JUnit XML for CI servers: one test case per candidate × property.

The layout is the one pytest writes (``<testsuites><testsuite><testcase>``), so GitHub Actions,
GitLab and Jenkins show each property as a test.  Mapping of outcomes:

* ``passed``: an empty ``<testcase>``;
* ``failed``: ``<failure type="property failed">``;
* ``xfailed`` (failed in a candidate marked ``expect = "fail"``): ``<skipped type="xfail">``;
* ``xpassed`` (no property of such a candidate failed): ``<failure type="xpass strict">``;
* ``error`` (the property could not be evaluated): ``<error>``.

The output is deterministic: no timestamps, no durations, no host name; attributes in a fixed
order.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from friwalk_verify.ci.results import ProjectResult, PropertyResult
from friwalk_verify.outcomes import PropertyOutcome

__all__ = ["to_junit_xml", "write_junit"]


def _counts(props: tuple[PropertyResult, ...]) -> dict[str, str]:
    failures = sum(p.outcome in (PropertyOutcome.FAILED, PropertyOutcome.XPASSED) for p in props)
    errors = sum(p.outcome == PropertyOutcome.ERROR for p in props)
    skipped = sum(p.outcome == PropertyOutcome.XFAILED for p in props)
    return {"tests": str(len(props)), "failures": str(failures), "errors": str(errors),
            "skipped": str(skipped)}


def _case(suite: ET.Element, p: PropertyResult, source: str) -> None:
    attrs = {"classname": f"friwalk.{p.candidate}", "name": p.name, "file": source}
    if p.line is not None:
        attrs["line"] = str(p.line)  # where the requirement is written in the project file
    case = ET.SubElement(suite, "testcase", attrs)
    summary = f"measured {p.measured_text}, required {p.bound} ({p.status.value})"
    body = f"{summary}\nmethod: {p.method}\n{p.detail}".rstrip()
    if p.outcome == PropertyOutcome.FAILED:
        ET.SubElement(case, "failure", {"message": summary, "type": "property failed"}).text = body
    elif p.outcome == PropertyOutcome.XPASSED:
        message = f"XPASS(strict): candidate {p.candidate} is expected to fail but passed"
        ET.SubElement(case, "failure", {"message": message, "type": "xpass strict"}).text = body
    elif p.outcome == PropertyOutcome.XFAILED:
        ET.SubElement(case, "skipped", {"message": f"expected failure: {summary}",
                                        "type": "xfail"}).text = body
    elif p.outcome == PropertyOutcome.ERROR:
        ET.SubElement(case, "error", {"message": p.detail, "type": "not evaluated"}).text = body
    else:
        ET.SubElement(case, "system-out").text = body


def to_junit_xml(result: ProjectResult, *, suite_name: str = "friwalk-verify ci") -> str:
    """The JUnit XML document of a project run, as text.

    Parameters
    ----------
    result : ProjectResult
        From :func:`friwalk_verify.ci.properties.evaluate_project`.
    suite_name : str
        The ``name`` of the ``<testsuite>``.
    """
    props = result.properties
    root = ET.Element("testsuites", {"name": "friwalk-verify", **_counts(props)})
    suite = ET.SubElement(root, "testsuite", {"name": suite_name, **_counts(props)})
    ET.SubElement(ET.SubElement(suite, "properties"), "property",
                  {"name": "config", "value": result.source})
    for p in props:
        _case(suite, p, result.source)
    ET.indent(root)
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def write_junit(result: ProjectResult, path: str | Path) -> Path:
    """Write :func:`to_junit_xml` to ``path`` (UTF-8, atomically); returns the path."""
    from friwalk_verify._atomic import write_text

    return write_text(Path(path), to_junit_xml(result))  # atomic: concurrent writers never mix
