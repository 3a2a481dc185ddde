# Documentation site: `mkdocs build --strict` (or `mkdocs serve`) from the repository root.
# Needs the `docs` packages (mkdocs, mkdocs-material, mkdocstrings[python]); see docs/index.md.
site_name: flexmech_problems
site_description: >-
  Synthesis of flexible mechanisms (slider-crank, four-bar) as pymoo and Optuna problems,
  with a batched kineto-elastodynamic model.
docs_dir: docs
site_dir: site
use_directory_urls: false   # pages are NAME.html: relative links also work from the file system

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    scheme: default

# Links from the pages to repository files outside docs/ (../studies/quick.toml, ../tests/...)
# are checked to exist and shown as repository paths by docs/hooks/repo_links.py; every other
# broken link, a missing page in the nav or a docstring mkdocstrings cannot render is a warning,
# and `--strict` turns warnings into errors.
hooks:
  - docs/hooks/repo_links.py
exclude_docs: |
  hooks/

validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            # the docstrings' Sphinx roles (:func:`x`) as inline code
            extensions:
              - docs/hooks/griffe_sphinx_roles.py:SphinxRolesAsCode
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: false
            separate_signature: true
            merge_init_into_class: true
            members_order: source
            heading_level: 2
            show_if_no_docstring: false
            filters: ["!^_"]

nav:
  - Home: index.md
  - Guide:
      - The model: model.md
      - Validation: validation.md
      - Linkages and the six-bar: linkages.md
      - Synthesis problems: problems.md
      - Fixed weights or a Pareto front: pareto.md
      - Well-posed synthesis and design problems: well_posed.md
      - Differences from the paper: differences.md
      - Agreement with the paper's tables: paper_agreement.md
      - Performance: performance.md
      - Testing: testing.md
      - Command line: cli.md
      - GUI: gui.md
      - Optuna: optuna.md
      - Campaigns: campaigns.md
      - Notebooks: notebooks.md
      - How to cite: citing.md
      - Versions and deprecations: releases.md
      - Architecture: architecture.md
  - API reference:
      - Overview: api/index.md
      - Mechanics: api/mechanics.md
      - Targets and errors: api/synthesis.md
      - Problems: api/problems.md
      - Algorithms: api/algorithms.md
      - Optuna integration: api/optuna.md
      - Campaigns and paper rows: api/campaigns.md
      - Command line API: api/cli.md
      - Plotting: api/plotting.md
      - Paper data: api/data.md
