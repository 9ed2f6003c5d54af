# The documentation site: `pip install -e ".[docs]"`, then `mkdocs serve` (a local, searchable
# site) or `mkdocs build --strict` (what CI checks: no broken link, every page in the nav).
# The pages are plain Markdown in docs/ and read as they are on the forge too.
site_name: pkm-stiffness
site_description: Beam finite-element verification of closed-form stiffness models of planar parallel kinematic machines
docs_dir: docs
repo_name: pkm-stiffness
strict: true
validation:
  anchors: warn          # a link to a heading that is not there fails the strict build
exclude_docs: |
  *.py
hooks:
  - docs/mkdocs_hooks.py
theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - navigation.footer
    - search.highlight
    - search.suggest
    - content.code.copy
    - toc.follow
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            heading_level: 3
markdown_extensions:
  - abbr
  - admonition
  - attr_list
  - footnotes
  - md_in_html
  - tables
  - toc:
      permalink: true
      # heading anchors as the forge makes them, so a link written for the forge works here too
      slugify: !!python/object/apply:pymdownx.slugs.slugify {kwds: {case: lower}}
  - pymdownx.details
  - pymdownx.highlight:
      anchor_linenums: true
  - pymdownx.inlinehilite
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: [.]
      check_paths: true
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Describe your own machine: describe-your-machine.md
  - Case-file reference: case-files.md
  - Command line and outputs: cli.md
  - Reading the results: reading-results.md
  - Machines shipped: machines.md
  - Spatial machines: spatial-machines.md
  - Legs as serial chains: spatial-chains.md
  - Machines of lower mobility: lower-mobility.md
  - Dynamics: dynamics.md
  - Stiffness under load: loaded.md
  - Design studies: design-studies.md
  - Design studies as data: design-data.md
  - What each assumption costs: assumptions.md
  - Verification: verification.md
  - Speed: speed.md
  - The frame solver: frame-solver.md
  - The frame solver in space: space-frame.md
  - Python API: api.md
  - Troubleshooting: troubleshooting.md
  - Changelog: changelog.md
