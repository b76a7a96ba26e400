"""Run every ``benchmarks/bench_*.py`` module in turn and write ``benchmarks/results.json``."""

from __future__ import annotations

import importlib
import json
import pkgutil
import sys
from pathlib import Path


def main(argv: list[str] | None = None) -> int:
    here = Path(__file__).parent
    names = sorted(m.name for m in pkgutil.iter_modules([str(here)]) if m.name.startswith("bench_"))
    wanted = set(argv or [])
    results = {}
    for name in names:
        if wanted and name not in wanted:
            continue
        print(f"== {name}", flush=True)
        results[name] = importlib.import_module(f"benchmarks.{name}").main([])
    out = here / "results.json"
    out.write_text(json.dumps(results, indent=2, sort_keys=True, default=str) + "\n")
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
