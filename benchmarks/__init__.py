"""Benchmarks: each ``bench_*.py`` module has ``main(argv=None) -> dict`` and prints its table.

Every benchmark measures a baseline in the same run and reports the ratio against it.
Run all with ``python -m benchmarks`` (``make bench``), one with ``python -m benchmarks.bench_x``.
"""
