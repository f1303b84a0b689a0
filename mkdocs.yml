# The documentation site: `make docs` builds it into site/ (with the API reference);
# tests/test_docs_site.py builds it with --strict (without the API pages, to stay quick).
# Pages generated at build time (command reference, vehicle-file fields, API): docs/hooks/generate.py.
# A docs/*.md page missing from the nav below is added under "More" by the hook: move it into its section.
site_name: rotorlab
site_description: Rotorcraft as multibody systems — velocity-transformation equations of motion, simulation and analysis on one CasADi graph
docs_dir: docs
site_dir: site
use_directory_urls: false      # page.html links: the built site works opened from disk (file://), no server
exclude_docs: |
  /hooks/

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.suggest
  palette:
    - scheme: default
      primary: indigo
      toggle: {icon: material/brightness-7, name: Dark mode}
    - scheme: slate
      primary: indigo
      toggle: {icon: material/brightness-4, name: Light mode}

hooks:
  - docs/hooks/generate.py

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

# links and anchors are checked; with --strict every warning fails the build. A page left out of the nav
# cannot happen (the hook adds it under "More"); the warning guards the hook.
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            docstring_options:
              warn_unknown_params: false    # a class documents its **options keys under Parameters
              warn_missing_types: false
            show_source: false
            show_submodules: true
            members_order: source
            show_root_heading: false
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts:
      - The method: method.md
      - Frames and sign conventions: conventions.md
      - Two formulations: formulations.md
      - Architecture: architecture.md
  - Tutorials:
      - tutorials.md
      - "Seed 000: intermeshing quadrotor":
          - The model: intermeshing-quadrotor.md
          - Flight scenarios: intermeshing-flight.md
      - "Seed 001: coaxial fixed-pitch":
          - The model: coaxial-fixed-pitch.md
          - Model vs flight log: flight-logs.md
          - Joint-position study: joint-position-study.md
      - "Seed 002: flexible XSF quadrotor": xsf-flexible-quadrotor.md
      - "Seed 003: simple helicopter model":
          - The report's model: seed-003-report-model.md
          - Single-rotor helicopter: single-rotor-helicopter.md
          - Mars helicopter: mars-helicopter.md
  - User guide:
      - Vehicle descriptions: vehicle-format.md
      - Presets: presets.md
      - Rotors: rotors.md
      - Airframe aerodynamics: airframe-aerodynamics.md
      - Custom loads: custom-loads.md
      - Closed loop: closed-loop.md
      - Identification: identification.md
      - Sweeps: sweeps.md
      - Animation: animation.md
      - Reports and plots: report.md
      - Performance: performance.md
      - Reinforcement learning: rl.md
  - Reference:
      - The command line: cli.md
      - Command reference: reference/cli.md
      - "Vehicle file: fields": reference/vehicle-fields.md
  - Development:
      - Testing: testing.md
