site_name: pymoo-sgr
site_description: Design soft growing ("vine") robot manipulators with pymoo (arXiv 2501.00368)
docs_dir: docs
theme:
  name: readthedocs
  highlightjs: true
  navigation_depth: 3
strict: true
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Concepts: concepts.md
  - Quickstart: quickstart.md
  - Tutorials (notebooks):
      - Quickstart: notebooks/quickstart.ipynb
      - Your own task: notebooks/custom_task.ipynb
      - A small study: notebooks/small_study.ipynb
  - Task files: task_files.md
  - Material lost in bends: material_loss.md
  - Holding its own weight: statics.md
  - Rank Partitioning: rank_partitioning.md
  - Algorithms: algorithms.md
  - The search: search.md
  - From a design to a robot: building.md
  - For pymoo users: pymoo.md
  - Study: study.md
  - Replication: replication.md
  - Third-party algorithms: third_party.md
  - The studio: studio.md
  - Command line: cli.md
  - Extending pymoo-sgr: extending.md
  - How the package is built: architecture.md
  - API reference: api.md
# the pictures in docs/figures are drawn by the package (python tools/docs_figures.py) and committed
exclude_docs: |
  data/
markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - tables
  - fenced_code
plugins:
  - search
  # the tutorials are notebooks, executed when the site builds (a failing cell fails it)
  - mkdocs-jupyter:
      include: ["*.ipynb"]
      execute: true
      allow_errors: false
      cache: false
      include_source: true
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            members_order: source
            show_root_heading: true
            show_root_full_path: true
            heading_level: 3
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            filters: ["!^_"]
