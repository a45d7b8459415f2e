site_name: thickflow_events
site_description: Exact event-driven solutions of the thick-flow sandpile equations, with no grid
docs_dir: docs
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
exclude_docs: |
  /hooks.py
  __pycache__/

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Physics reference: model.md
  - Concepts: concepts.md
  - Architecture: architecture.md
  - API reference: api.md
  - CLI reference: cli.md
  - Notebooks:
      - notebooks/README.md
      - notebooks/01-how-sandpiles-spill.ipynb
      - notebooks/02-piles-and-schedules.ipynb
      - notebooks/03-finite-cells.ipynb
      - notebooks/04-grid-convergence.ipynb
      - notebooks/05-thick-avalanches.ipynb
  - Validation: validation.md
  - Performance: performance.md
  - How to cite: cite.md
  - Changelog: changelog.md

markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

extra_javascript:
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_root_heading: true
            show_root_full_path: false
            show_source: false
            members_order: source
            separate_signature: true
            show_signature_annotations: true
            filters: ["!^_"]
  - mkdocs-jupyter:
      include: ["*.ipynb"]
      execute: true
      allow_errors: false
      cache: false
      include_source: true

hooks:
  - docs/hooks.py
