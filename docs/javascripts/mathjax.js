// MathJax (vendored in javascripts/mathjax/, offline) for the \( ... \) and \[ ... \] spans that pymdownx.arithmatex (generic mode) writes:
// the mathematics of the docstrings and pages is typeset in the browser.  From the
// mkdocs-material documentation (reference/math, MathJax); re-typesets on instant navigation.
window.MathJax = {
  tex: {
    inlineMath: [["\\(", "\\)"]],
    displayMath: [["\\[", "\\]"]],
    processEscapes: true,
    processEnvironments: true
  },
  options: {
    ignoreHtmlClass: ".*|",
    processHtmlClass: "arithmatex"
  },
  // offline: SVG output needs no font files, and nothing is loaded from elsewhere
  svg: { fontCache: "global" },
  loader: { load: [] }
};

if (typeof document$ !== "undefined") {
  document$.subscribe(() => {
    MathJax.startup.output.clearCache();
    MathJax.typesetClear();
    MathJax.texReset();
    MathJax.typesetPromise();
  });
}
