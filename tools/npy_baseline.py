"""Print the ``NPY_DISABLE_CPU_FEATURES`` value that limits numpy's dispatch to its baseline.

numpy runs SIMD kernels chosen at import time for the CPU it finds (``__cpu_dispatch__``, the
targets above the compiled-in ``__cpu_baseline__``); the last digits of some results depend on
that choice.  ``.ci/run`` reruns the reproducibility-sensitive tests with every dispatch target
this CPU supports disabled, so that they run as they would on the oldest CPU numpy supports::

    export NPY_DISABLE_CPU_FEATURES="$(python tools/npy_baseline.py)"

The list is read at run time (it differs between CPUs and numpy versions); it is empty on a CPU
that has nothing above the baseline.  Run it without the variable set.
"""

from __future__ import annotations


def features_above_baseline() -> list[str]:
    """The dispatch targets this CPU supports and the baseline does not include."""
    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:  # numpy < 2
        from numpy.core import _multiarray_umath as umath  # type: ignore[no-redef]
    supported = umath.__cpu_features__
    baseline = set(umath.__cpu_baseline__)
    return [name for name in umath.__cpu_dispatch__
            if supported.get(name) and name not in baseline]


if __name__ == "__main__":
    print(" ".join(features_above_baseline()))
