site_name: atvsim
site_description: Kinematics and dynamics of articulated tracked vehicles
repo_url: https://github.com/atvsim/atvsim
docs_dir: docs
strict: true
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
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true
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
  - Architecture: architecture.md
  - Theory: theory.md
  - Terramechanics (soils): terramechanics.md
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
      - Linearisation, stepping, FMU, animation: api/interop.md
      - The seed paper: api/paper.md
      - Compiled core: api/core.md
