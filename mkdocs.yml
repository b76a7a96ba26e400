# The documentation site: `make docs` builds it strictly into site/ (a broken reference fails).
site_name: friwalk-verify
site_description: Machine-checked analysis of the FriWalk bang-bang path follower
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  # no web fonts from a CDN: the system fonts (the site works offline)
  font: false
  features:
    - navigation.sections
    - content.code.copy
nav:
  - Getting started: index.md
  - "Tutorial: from refuted to verified to CI": tutorial.md
  - User guide:
      - "check: verify a δ": guide/check.md
      - "derive: the derivations": guide/derivations.md
      - "simulate: the hybrid closed loop": guide/simulate.md
      - "optimal, compare, synthesize": guide/optimal.md
      - "figures and notebooks": guide/figures.md
      - "brakes: the dynamic model": guide/brakes.md
      - "robustness: the walker as built": guide/robustness.md
      - "ci: property checks in CI": guide/ci.md
      - "design: a certified δ from requirements": guide/design.md
      - "sweep: grids on Dask": guide/sweep.md
      - Budgets and limits: guide/budgets.md
      - Benchmarks: guide/benchmarks.md
  - Conventions: conventions.md
  - Findings about the paper: findings.md
  - Figure gallery: figures.md
  - Notebooks:
      - notebooks.md
      - notebooks/01_derivations_tour.md
      - notebooks/02_verify_delta.md
      - notebooks/03_approach_vs_optimal.md
      - notebooks/04_path_following.md
      - notebooks/05_brake_dynamics.md
      - notebooks/06_uncooperative_user.md
  - JSON outputs and their schema: schema.md
  - Architecture: architecture.md
  - API reference:
      - verify and its report: api/check.md
      - simulate and simulate_batch: api/simulation.md
      - friwalk_verify.testing: api/testing.md
      - Conventions, errors, outcomes: api/core.md
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
extra_javascript:
  # typesets the arithmatex spans in the browser, offline: MathJax 3 (TeX in, SVG out, no font
  # files) is vendored in docs/javascripts/mathjax/ (no CDN at build or view time)
  - javascripts/mathjax.js
  - javascripts/mathjax/tex-svg.js
hooks:
  # executes notebooks/*.ipynb and adds them as pages notebooks/NAME.md (tools/mkdocs_notebooks.py)
  - tools/mkdocs_notebooks.py
  # the docstrings' reST :math: roles and .. math:: blocks as MathJax spans (tools/mkdocs_math.py)
  - tools/mkdocs_math.py
  # the JSON Schemas shipped in friwalk_verify/schemas/, published as schema/NAME.json
  - tools/mkdocs_schemas.py
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            members_order: source
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
