"""MkDocs hook: the reStructuredText mathematics of the numpydoc docstrings, typeset on the site.

The docstrings write their mathematics as reST, ``:math:`x``` inline and a ``.. math::``
block, which mkdocstrings passes through Markdown unchanged: the page would show
``:math:<code>\\tilde l</code>`` and a code block.  This hook rewrites both, after rendering,
into the spans that ``pymdownx.arithmatex`` (generic mode) writes for the Markdown pages, so that
MathJax (``docs/javascripts/mathjax.js``) typesets them all alike.
"""

from __future__ import annotations

import re
from typing import Any

_INLINE = re.compile(r":math:<code>(.*?)</code>", re.S)
_BLOCK = re.compile(r"<p>\.\. math::</p>\s*<pre><code>(.*?)</code></pre>", re.S)


def typeset(html: str) -> str:
    """``html`` with reST math roles and blocks as arithmatex spans.

    >>> typeset("a :math:<code>\\\\tilde l</code> b")
    'a <span class="arithmatex">\\\\(\\\\tilde l\\\\)</span> b'
    """
    html = _BLOCK.sub(lambda m: f'<div class="arithmatex">\\[{m.group(1).strip()}\\]</div>', html)
    return _INLINE.sub(lambda m: f'<span class="arithmatex">\\({m.group(1)}\\)</span>', html)


def on_post_page(output: str, page: Any, config: Any) -> str:
    """MkDocs event: rewrite every page's HTML (pages without reST math are unchanged)."""
    return typeset(output)
