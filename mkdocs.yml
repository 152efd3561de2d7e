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
  - Quickstart: quickstart.md
  - Task files: task_files.md
  - Rank Partitioning: rank_partitioning.md
  - Algorithms: algorithms.md
  - The search: search.md
  - Study: study.md
  - Command line: cli.md
  - API reference: api.md
markdown_extensions:
  - toc:
      permalink: true
  - admonition
  - tables
  - fenced_code
plugins:
  - search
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
