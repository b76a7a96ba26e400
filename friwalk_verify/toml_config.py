"""Reading TOML input files (``ci``'s project file, ``sweep``'s sweep file): errors with file,
line, key and value (ground floor; imports :mod:`friwalk_verify.errors` and
:mod:`friwalk_verify.conventions`).

:mod:`tomllib` does not report where a key stands: :class:`KeyLines` scans the already valid
text once more and maps every key path (keys and array indices, as in the parsed document) to its
1-based line, and :func:`dotted_key` writes such a path the way the messages show it.
:func:`read_toml_text` reads a file with a size bound and strict UTF-8, and :func:`parse_toml`
parses it (invalid or too deeply nested TOML is a :class:`ConfigError` with the line).
:class:`TomlChecker` holds the checks both files share (a table of known keys, a bounded number
or integer, a ``[low, high]`` pair, the ``[walker]`` table); each raises :class:`ConfigError`
naming the line.
"""

from __future__ import annotations

import math
import os
import re
import tomllib
from collections.abc import Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any, Final

from friwalk_verify.conventions import WalkerParameters
from friwalk_verify.errors import InvalidArgument

__all__ = ["ConfigError", "KeyLines", "dotted_key", "TomlChecker", "MAX_CONFIG_BYTES",
           "read_toml_text", "parse_toml"]

#: Largest TOML file read (bytes): ``--config /dev/zero`` must not read without bound.
MAX_CONFIG_BYTES: Final = 1 << 20


class ConfigError(InvalidArgument):
    """A bad project file: names the file, the line, the key and the value.

    Examples
    --------
    >>> str(ConfigError("walker.speed", 0.0, "a non-zero speed", file="friwalk.toml", line=4))
    'friwalk.toml:4: walker.speed=0.0: expected a non-zero speed'
    """

    def __init__(
        self, name: str, value: Any, expected: str, *, file: str, line: int | None
    ) -> None:
        super().__init__(name, value, expected)
        self.file = file
        self.line = line
        where = f"{file}:{line}" if line is not None else f"{file}"
        self.args = (f"{where}: {self.args[0]}",)


_BARE = re.compile(r"[A-Za-z0-9_-]+")  # a bare TOML key


class KeyLines:
    """Line numbers (1-based) of every key, array element and table header of a TOML text.

    Paths are tuples of keys and array indices, as in the parsed document: the second
    ``[[candidate]]`` is ``("candidate", 1)``, its ``require.feasible`` is
    ``("candidate", 1, "require", "feasible")``.  The text must already be valid TOML.

    Examples
    --------
    >>> lines = KeyLines('a = 1\\n[[c]]\\nx = 1\\n[[c]]\\nx.y = [\\n  1,\\n  2]\\n')
    >>> lines.line(("c", 1, "x", "y", 1)), lines.line(("c", 0, "x")), lines.line(("zz",))
    (7, 3, None)
    """

    def __init__(self, text: str) -> None:
        self._s = text
        self._i = 0
        self._line = 1
        self._lines: dict[tuple[Any, ...], int] = {}
        try:
            self._document()
        except (IndexError, ValueError):  # pragma: no cover - tomllib accepted the text
            pass

    def line(self, path: tuple[Any, ...]) -> int | None:
        """The line of ``path``, else of its nearest recorded ancestor, else ``None``."""
        for n in range(len(path), 0, -1):
            if path[:n] in self._lines:
                return self._lines[path[:n]]
        return None

    # -- scanning --------------------------------------------------------------------------
    def _peek(self, k: int = 0) -> str:
        j = self._i + k
        return self._s[j] if j < len(self._s) else ""

    def _advance(self, n: int = 1) -> None:
        self._line += self._s.count("\n", self._i, self._i + n)
        self._i += n

    def _record(self, path: tuple[Any, ...]) -> None:
        self._lines.setdefault(path, self._line)

    def _skip(self, newlines: bool) -> None:
        while self._i < len(self._s):
            c = self._peek()
            if c in " \t\r" or (newlines and c == "\n"):
                self._advance()
            elif c == "#":
                end = self._s.find("\n", self._i)
                self._advance((len(self._s) if end < 0 else end) - self._i)
            else:
                return

    def _key(self) -> list[str]:
        parts = []
        while True:
            self._skip(newlines=False)
            c = self._peek()
            if c in "\"'":
                parts.append(self._string())
            else:
                m = _BARE.match(self._s, self._i)
                if m is None:
                    raise ValueError("bad key")
                parts.append(m.group())
                self._advance(m.end() - self._i)
            self._skip(newlines=False)
            if self._peek() != ".":
                return parts
            self._advance()

    def _string(self) -> str:
        q = self._peek()
        if self._s.startswith(q * 3, self._i):
            end = self._s.find(q * 3, self._i + 3)
            while q == '"' and end > 0 and _escaped(self._s, end):
                end = self._s.find(q * 3, end + 1)
            while self._peek(end - self._i + 3) == q:  # up to two quotes end the content
                end += 1
            value = self._s[self._i + 3 : end]
            self._advance(end + 3 - self._i)
            return value
        end = self._s.find(q, self._i + 1)
        while q == '"' and _escaped(self._s, end):
            end = self._s.find(q, end + 1)
        value = self._s[self._i + 1 : end]
        self._advance(end + 1 - self._i)
        return value

    def _value(self, path: tuple[Any, ...]) -> None:
        c = self._peek()
        if c in "\"'":
            self._string()
        elif c == "[":
            self._advance()
            index = 0
            while True:
                self._skip(newlines=True)
                if self._peek() == "]":
                    self._advance()
                    return
                self._record(path + (index,))
                self._value(path + (index,))
                self._skip(newlines=True)
                if self._peek() == ",":
                    self._advance()
                index += 1
        elif c == "{":
            self._advance()
            while True:
                self._skip(newlines=False)
                if self._peek() == "}":
                    self._advance()
                    return
                self._assignment(path)
                self._skip(newlines=False)
                if self._peek() == ",":
                    self._advance()
        else:
            m = re.compile(r"[^,\]}#\n]*").match(self._s, self._i)
            assert m is not None
            self._advance(m.end() - self._i)

    def _assignment(self, table: tuple[Any, ...]) -> None:
        parts = self._key()
        for n in range(1, len(parts) + 1):
            self._record(table + tuple(parts[:n]))
        self._skip(newlines=False)
        if self._peek() != "=":
            raise ValueError("expected =")
        self._advance()
        self._skip(newlines=False)
        self._value(table + tuple(parts))

    def _document(self) -> None:
        table: tuple[Any, ...] = ()
        arrays: dict[tuple[Any, ...], int] = {}  # resolved array-of-tables path -> count
        while True:
            self._skip(newlines=True)
            if self._i >= len(self._s):
                return
            if self._peek() != "[":
                self._assignment(table)
                continue
            double = self._s.startswith("[[", self._i)
            self._advance(2 if double else 1)
            parts = self._key()
            self._advance(2 if double else 1)
            resolved: list[Any] = []
            for n, part in enumerate(parts):
                resolved.append(part)
                key = tuple(resolved)
                if double and n == len(parts) - 1:
                    arrays[key] = arrays.get(key, 0) + 1
                    self._record(key)
                    resolved.append(arrays[key] - 1)
                elif key in arrays:
                    resolved.append(arrays[key] - 1)
                self._record(tuple(resolved))
            table = tuple(resolved)


def read_toml_text(path: str | os.PathLike[str], *, name: str = "--config") -> str:
    """The UTF-8 text of a TOML file, read with a bound of :data:`MAX_CONFIG_BYTES`.

    Raises :class:`ConfigError` (with the line) for invalid UTF-8, and
    :class:`~friwalk_verify.errors.InvalidArgument` naming ``name`` for an unreadable or too
    large file.
    """
    p = Path(path)
    try:
        with open(p, "rb") as handle:
            raw = handle.read(MAX_CONFIG_BYTES + 1)
    except OSError as exc:
        raise InvalidArgument(name, str(p), f"a readable file ({exc.strerror})") from None
    if len(raw) > MAX_CONFIG_BYTES:
        raise InvalidArgument(name, str(p), f"a TOML file of at most {MAX_CONFIG_BYTES} bytes")
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise ConfigError("text", raw[exc.start:exc.start + 4], f"UTF-8 text (byte "
                          f"{exc.start}: {exc.reason})", file=str(p), line=line) from None


def parse_toml(text: str, *, source: str) -> tuple[dict[str, Any], KeyLines]:
    """The parsed document and its :class:`KeyLines`; invalid TOML, or TOML nested deeper
    than Python's recursion limit lets :mod:`tomllib` read, is a :class:`ConfigError`.

    Examples
    --------
    >>> parse_toml("a = [1, 2]", source="f.toml")[0]
    {'a': [1, 2]}
    >>> parse_toml("a = " + "[" * 5000 + "]" * 5000, source="f.toml")
    Traceback (most recent call last):
    ...
    friwalk_verify.toml_config.ConfigError: f.toml: text='a = [[[[[[[[[[...': expected TOML ...
    """
    try:
        return tomllib.loads(text), KeyLines(text)
    except tomllib.TOMLDecodeError as exc:
        m = re.search(r"at line (\d+)", str(exc))
        line = int(m.group(1)) if m else None
        rows = text.splitlines()
        bad = rows[line - 1].strip() if line and line <= len(rows) else ""
        raise ConfigError("text", bad, f"valid TOML ({exc})", file=source, line=line) from None
    except RecursionError:
        raise ConfigError("text", text[:14] + "...", "TOML nested at most a few hundred "
                          "levels deep", file=source, line=None) from None


def _escaped(s: str, j: int) -> bool:
    """Whether the character at ``j`` is preceded by an odd number of backslashes."""
    n = 0
    while j - 1 - n >= 0 and s[j - 1 - n] == "\\":
        n += 1
    return n % 2 == 1


def dotted_key(path: tuple[Any, ...]) -> str:
    """A key path as it is written in messages: ``candidate[1].require."a b"``.

    Examples
    --------
    >>> dotted_key(("candidate", 1, "require", "a b")), dotted_key(())
    ('candidate[1].require."a b"', '<top level>')
    """
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            part = part if _BARE.fullmatch(part) else f'"{part}"'
            out += f".{part}" if out else part
    return out or "<top level>"


class TomlChecker:
    """The checks of a parsed TOML document shared by ``ci`` and ``sweep``.

    ``source`` names the file in messages, ``lines`` gives their line, and ``root`` is the key
    path of the checked table inside the document (``("tool", "friwalk-verify")`` in a
    ``pyproject.toml``).  Every check returns the clean value or raises :class:`ConfigError`.

    Examples
    --------
    >>> check = TomlChecker("f.toml", KeyLines("x = 0\\n"))
    >>> check.number(("x",), 0, low=0.0, strict_low=True)
    Traceback (most recent call last):
    ...
    friwalk_verify.toml_config.ConfigError: f.toml:1: x=0: expected a number > 0
    """

    def __init__(self, source: str, lines: KeyLines, root: tuple[Any, ...] = ()) -> None:
        self.source = source
        self.lines = lines
        self.root = root

    def fail(self, path: tuple[Any, ...], value: Any, expected: str) -> ConfigError:
        """The error for the value at ``path`` (below ``root``), with its file and line."""
        return ConfigError(
            dotted_key(self.root + path), value, expected, file=self.source,
            line=self.lines.line(self.root + path),
        )

    def table(self, path: tuple[Any, ...], value: Any, allowed: tuple[str, ...]) -> Mapping:
        """``value`` if it is a table whose keys are all in ``allowed``."""
        if not isinstance(value, Mapping):
            raise self.fail(path, value, "a table")
        for key in value:
            if key not in allowed:
                raise self.fail(path + (key,), value[key], f"a known key: {', '.join(allowed)}")
        return value

    def number(self, path: tuple[Any, ...], value: Any, *, low: float | None = None,
               high: float | None = None, strict_low: bool = False,
               nonzero: bool = False) -> float:
        """A finite number in ``[low, high]`` (``(low, high]`` with ``strict_low``), as float."""
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(path, value, "a number")
        if not math.isfinite(value):
            raise self.fail(path, value, "a finite number")
        if low is not None and (value < low or (strict_low and value == low)):
            raise self.fail(path, value, f"a number {'>' if strict_low else '>='} {low:g}")
        if high is not None and value > high:
            raise self.fail(path, value, f"a number <= {high:g}")
        if nonzero and value == 0:
            raise self.fail(path, value, "a non-zero number")
        return float(value)

    def integer(self, path: tuple[Any, ...], value: Any, low: int,
                high: int | None = None) -> int:
        """An integer (not a bool) in ``[low, high]`` (no upper bound but int64's if ``None``)."""
        top = 2**63 - 1 if high is None else high
        if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= top:
            raise self.fail(path, value, f"an integer in [{low}, {high}]" if high is not None
                            else f"an integer >= {low}")
        return int(value)

    def interval(self, path: tuple[Any, ...], value: Any) -> tuple[float, float]:
        """A pair ``[low, high]`` of finite numbers with ``low < high``."""
        if not isinstance(value, list) or len(value) != 2:
            raise self.fail(path, value, "a pair [low, high]")
        low = self.number(path + (0,), value[0])
        high = self.number(path + (1,), value[1])
        if not low < high:
            raise self.fail(path, value, "a pair [low, high] with low < high")
        return (low, high)

    def walker(self, value: Any) -> WalkerParameters:
        """The ``[walker]`` table: :class:`~friwalk_verify.conventions.WalkerParameters`."""
        table = self.table(("walker",), value, tuple(f.name for f in fields(WalkerParameters)))
        for key, item in table.items():
            self.number(("walker", key), item)
        try:
            return WalkerParameters(**table)
        except InvalidArgument as exc:
            raise self.fail(("walker", exc.name), exc.value, exc.expected) from None
