"""The ``closed_loop`` object is the same on a quiet machine and under CPU load (issue 18 §3).

The box cover stops on a work budget (``effort``, arc enclosures), not on the clock, so a
design decided by the transition graph gives the same certificate however busy the machine
is.  Two fresh processes compute it for ``pi/2*tanh(1.25*l)`` on [-2, 2], the second beside two
CPU-burning processes that this test spawns (and kills in a ``finally``); their ``to_dict()``
without ``elapsed`` must be equal.  The wall-clock backstop is set far out (600 s), and each
result must say it did not fire: then nothing in it depends on the machine's speed.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

_CERTIFY = """
import json
from friwalk_verify.certify.closed_loop.certificate import certify_closed_loop
from friwalk_verify.model.expression import parse_expression
cert = certify_closed_loop(parse_expression("pi/2*tanh(1.25*l)"), (-2.0, 2.0), timeout=600.0)
out = cert.to_dict()
out.pop("elapsed")
print(json.dumps(out, sort_keys=True))
"""
_BURN = "while True:\n    pass\n"


def _certificate() -> dict:
    proc = subprocess.run([sys.executable, "-c", _CERTIFY], capture_output=True, text=True,
                          check=True, timeout=300)
    return json.loads(proc.stdout)


@pytest.mark.slow
def test_closed_loop_object_is_the_same_quiet_and_under_cpu_load() -> None:
    quiet = _certificate()
    burners = [subprocess.Popen([sys.executable, "-c", _BURN]) for _ in range(2)]
    try:
        assert all(b.poll() is None for b in burners)  # the load is really there
        loaded = _certificate()
        assert all(b.poll() is None for b in burners)
    finally:
        for b in burners:
            b.kill()
            b.wait()
    assert quiet["status"] == "proved" and quiet["detail"].startswith("transition graph"), quiet
    assert not quiet["backstop"] and not loaded["backstop"]
    assert quiet["evaluations"] > 0
    assert loaded == quiet
