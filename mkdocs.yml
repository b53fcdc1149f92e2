site_name: atvsim
site_description: Kinematics and dynamics of articulated tracked vehicles
repo_url: https://github.com/atvsim/atvsim
docs_dir: docs
strict: true
# docs/gen: the generator of the result numbers, tables and figures (python docs/gen/generate.py);
# docs/generated: what it wrote, included by the pages (snippets) or filled in by the hook (numbers).
hooks:
  - docs/gen/hooks.py
exclude_docs: |
  /gen/
  /generated/
theme:
  name: material
  features:
    - navigation.sections
    - content.code.copy
markdown_extensions:
  - admonition
  - toc:
      permalink: true
  - tables
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true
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
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            heading_level: 2
            members_order: source
            filters: ["!^_"]
nav:
  - Getting started: index.md
  - Answers to common questions: answers.md
  - Architecture: architecture.md
  - Theory: theory.md
  - Terramechanics (soils): terramechanics.md
  - The vehicle on snow: snow.md
  - Slopes, hydraulic steering, path following: slopes-hydraulics.md
  - How-to:
      - Vehicle, terrain and scenario files: howto-files.md
      - Steady turning: steady.md
      - Batches and sweeps (Dask): sweeps.md
      - Linear models, stability, FMU, animation: interop.md
      - Standard manoeuvres: maneuvers.md
      - Parameters from measurements: fit.md
  - Examples gallery: examples.md
  - Performance: performance.md
  - API reference:
      - Describing a model: api/model.md
      - Running a simulation: api/simulation.md
      - Kinematics, paths, steady turning: api/analysis.md
      - Soils (terramechanics): api/soil.md
      - Linearisation, stepping, FMU, animation: api/interop.md
      - The seed paper: api/paper.md
      - Compiled core: api/core.md
