r"""The tokens of the approach-function grammar (:mod:`friwalk_verify.model.expression`).

ASCII only; a character outside the grammar becomes a ``"bad"`` (or ``"non-ascii"``) token that the
parser reports when it reaches it, so errors come in reading order, each naming its column.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from friwalk_verify.errors import InvalidArgument

__all__ = ["Token", "token_error", "bad_token_error", "tokenize", "refuse_bad"]


# ASCII only: ``\d`` and ``\s`` would admit look-alike digits such as "３" or "٣" (re.ASCII).
_TOKEN = re.compile(
    r"(?P<space>[ \t\r\n]+)"
    r"|(?P<number>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z_0-9]*)"
    r"|(?P<op>\*\*|[-+*/(),])",
    re.ASCII,
)


@dataclass(frozen=True)
class Token:
    kind: str  # "number", "name", "op", "end"
    text: str
    column: int  # 1-based


def token_error(token: str, column: int, expected: str) -> InvalidArgument:
    exc = InvalidArgument("expression", token, f"{expected} (at column {column})")
    exc.column = column  # type: ignore[attr-defined]
    return exc


def bad_token_error(tok: Token) -> InvalidArgument:
    """The error for a character outside the grammar (``^`` gets the hint to write ``**``)."""
    hint = "; powers are written ** (e.g. l**2), not ^" if tok.text == "^" else ""
    return token_error(tok.text, tok.column, "a number, a name, or one of + - * / ** ( ) ," + hint)


def tokenize(text: str) -> list[Token]:
    tokens: list[Token] = []
    pos = 0
    while pos < len(text):
        match = _TOKEN.match(text, pos)
        if match is None:  # reported by the parser when reached, so errors come in order
            kind = "bad" if text[pos].isascii() else "non-ascii"
            tokens.append(Token(kind, text[pos], pos + 1))
            break
        kind = match.lastgroup or ""
        if kind != "space":
            tokens.append(Token(kind, match.group(), pos + 1))
        pos = match.end()
    tokens.append(Token("end", "", len(text) + 1))
    return tokens


def refuse_bad(tok: Token) -> None:
    if tok.kind == "bad":
        raise bad_token_error(tok)
    if tok.kind == "non-ascii":
        import unicodedata

        what = unicodedata.name(tok.text, "unnamed character")
        raise token_error(
            tok.text,
            tok.column,
            f"ASCII characters only (found U+{ord(tok.text):04X} {what}; write digits as 0-9)",
        )
