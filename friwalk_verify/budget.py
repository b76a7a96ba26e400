r"""Time budgets: every run ends, and an expired budget is an *inconclusive* answer, not a hang.

A :class:`Budget` is a frozen deadline on the monotonic clock, handed down explicitly to the verbs
that loop (``verify``, the simulators, ``evaluate_project``).  Code checks it cooperatively with
:meth:`Budget.check` at loop heads and between stages; on expiry that raises
:class:`BudgetExhausted`, which the verb turns into an inconclusive outcome that lists what was
decided before the deadline.

Cooperative checks cannot interrupt one long library call (a sympy simplification, a lambdify of
a huge tree), so :func:`backstop` adds a timer signal in the main thread that raises
:class:`BudgetExhausted` at the deadline plus a grace period wherever the interpreter is.  The
CLI installs it around each subcommand; structural limits (expression size, derivative size,
array sizes) keep the backstop a rare event.

Examples
--------
>>> b = Budget.start(10.0)
>>> b.expired(), 0.0 < b.remaining() <= 10.0
(False, True)
>>> Budget.unlimited().remaining()
inf
"""

from __future__ import annotations

import contextlib
import gc
import math
import signal
import sys
import threading
import time
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from friwalk_verify.errors import InvalidArgument

__all__ = ["Budget", "BudgetExhausted", "check_timeout", "backstop", "MAX_TIMEOUT"]

#: The largest accepted ``timeout`` in seconds (one day).
MAX_TIMEOUT = 86_400.0

#: Seconds past the deadline after which the backstop interrupts whatever is running.
GRACE = 2.0

#: Seconds between repeated backstop signals (one may land where it cannot propagate).
REFIRE = 0.25


class BudgetExhausted(BaseException):
    """The time budget ran out while ``stage`` was running (data for an inconclusive answer).

    Deliberately not an :class:`~friwalk_verify.errors.InvalidArgument`: the input was fine, the
    budget was too small for it.  A :class:`BaseException`, like :class:`KeyboardInterrupt`, so
    that a broad ``except Exception`` (a guard around a sympy call that means "refuse this
    constant", a simulator-failure report) cannot turn an expired budget into another answer.
    """

    def __init__(self, stage: str, seconds: float) -> None:
        self.stage = stage
        self.seconds = seconds
        super().__init__(f"time budget of {seconds:g} s exhausted during {stage}")


def check_timeout(name: str, value: Any) -> float | None:
    """``None`` (no budget) or a finite number of seconds in ``(0, MAX_TIMEOUT]``, else raise."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InvalidArgument(name, value, f"a number of seconds in (0, {MAX_TIMEOUT:g}]")
    if not math.isfinite(value) or not 0 < value <= MAX_TIMEOUT:
        raise InvalidArgument(name, value, f"a number of seconds in (0, {MAX_TIMEOUT:g}]")
    return float(value)


@dataclass(frozen=True, kw_only=True)
class Budget:
    """A deadline on :func:`time.monotonic`.

    Attributes
    ----------
    seconds : float
        The budget as given (``inf`` for no limit).
    deadline : float
        ``time.monotonic()`` value after which the budget is exhausted.
    """

    seconds: float
    deadline: float

    @classmethod
    def start(cls, seconds: float | None) -> Budget:
        """A budget of ``seconds`` from now (``None``: unlimited); validates ``seconds``."""
        checked = check_timeout("timeout", seconds)
        if checked is None:
            return cls.unlimited()
        return cls(seconds=checked, deadline=time.monotonic() + checked)

    @classmethod
    def unlimited(cls) -> Budget:
        """No deadline."""
        return cls(seconds=math.inf, deadline=math.inf)

    def remaining(self) -> float:
        """Seconds left (``inf`` when unlimited, ``0.0`` once expired)."""
        return max(0.0, self.deadline - time.monotonic())

    def expired(self) -> bool:
        """Whether the deadline has passed."""
        return time.monotonic() >= self.deadline

    def check(self, stage: str) -> None:
        """Raise :class:`BudgetExhausted` naming ``stage`` if the deadline has passed."""
        if self.expired():
            raise BudgetExhausted(stage, self.seconds)

    def fraction(self, share: float) -> Budget:
        """A sub-budget ending after ``share`` of the remaining time (the parent's deadline at
        most), for a stage that must leave time to the ones after it."""
        if math.isinf(self.deadline):
            return self
        return Budget(seconds=self.seconds, deadline=time.monotonic() + share * self.remaining())


#: Functions where an exception cannot propagate to the block: it is reported as "unraisable"
#: and lost.  A finaliser or the unraisable hook anywhere; the callbacks of :mod:`weakref`
#: (``weakref.finalize.__call__``, the dictionaries' and sets' ``remove``) only there.
_FINALISERS = frozenset({"__del__", "unraisable_hook"})
_WEAKREF_CALLBACKS = frozenset({"__call__", "remove", "_remove"})
_WEAKREF_FILES = ("weakref.py", "_weakrefset.py")


def _safe_point(frame: Any, entry: Any = None) -> bool:
    """Whether an exception raised in ``frame`` reaches the backstopped block intact.

    Not in a finaliser (``__del__``, a ``weakref`` callback), not in a garbage-collector
    callback (``gc.callbacks``: Hypothesis installs one), not in ``sys.unraisablehook``
    and not inside the import machinery (a module half executed would stay broken).  Only the
    frames entered since the block began count: the walk stops at ``entry``, the frame of the
    ``with`` statement (a block that itself runs during an import, a module's top-level code,
    is interrupted as any other).  Once per signal.
    """
    in_gc = {getattr(cb, "__code__", None) for cb in gc.callbacks}
    while frame is not None and frame is not entry:
        code = frame.f_code
        if code in in_gc or code.co_filename.startswith("<frozen importlib"):
            return False
        name = code.co_name
        if name in _FINALISERS or (
            name in _WEAKREF_CALLBACKS and code.co_filename.endswith(_WEAKREF_FILES)
        ):
            return False
        frame = frame.f_back
    return True


def _block_frame() -> Any:
    """The frame of the ``with`` statement that enters :func:`backstop` (the first one outside
    :mod:`contextlib`, above this generator)."""
    frame: Any = sys._getframe(2)
    while frame is not None and frame.f_code.co_filename == contextlib.__file__:
        frame = frame.f_back
    return frame


@contextlib.contextmanager
def backstop(budget: Budget, *, grace: float = GRACE) -> Iterator[None]:
    """Raise :class:`BudgetExhausted` in the main thread at ``deadline + grace`` (``SIGALRM``).

    The timer re-fires every :data:`REFIRE` seconds until the block is left.  A signal that lands
    where an exception could not propagate intact (a garbage-collector callback, a ``__del__``,
    the import machinery: :func:`_safe_point`) raises nothing, and a later one ends the block;
    one still lost (a C-level callback) is followed by the next.  A no-op for an unlimited
    budget, outside the main thread or where ``setitimer`` is missing.
    Backstops nest: an inner one never extends an outer deadline, and on exit the outer timer
    and handler are restored.
    """
    usable = (
        math.isfinite(budget.deadline)
        and threading.current_thread() is threading.main_thread()
        and hasattr(signal, "setitimer")
    )
    if not usable:
        yield
        return

    entry = _block_frame()

    def _expire(signum: int, frame: Any) -> None:
        if not _safe_point(frame, entry):
            return  # the next signal, REFIRE seconds later, tries again
        raise BudgetExhausted("a computation that does not check the budget", budget.seconds)

    started = time.monotonic()
    outer, outer_interval = signal.getitimer(signal.ITIMER_REAL)  # 0.0: no timer running
    mine = max(budget.remaining() + grace, 1e-3)
    previous = signal.signal(signal.SIGALRM, _expire)
    if outer and outer < mine:  # the outer deadline comes first: let the outer handler fire
        signal.signal(signal.SIGALRM, previous)
    else:
        signal.setitimer(signal.ITIMER_REAL, mine, REFIRE)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
        if outer:
            left = outer - (time.monotonic() - started)
            signal.setitimer(signal.ITIMER_REAL, max(left, 1e-3), outer_interval)
