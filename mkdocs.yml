site_name: atstar
site_description: "AT*: heading-stable path re-planning for person-following robots"
docs_dir: docs
site_dir: build/site
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/cli_reference.py
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
    - search.highlight
markdown_extensions:
  - tables
  - admonition
  - attr_list
  - md_in_html
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.snippets:
      check_paths: true
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            relative_crossrefs: true
            scoped_crossrefs: true
validation:
  nav:
    omitted_files: warn
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Tutorials:
      - A map of your own: tutorials/own-map.md
      - Following in the simulator: tutorials/simulator.md
      - Real pedestrians: tutorials/pedestrians.md
      - Replaying a bag: tutorials/replay.md
      - On a robot with ROS 2: ros2.md
  - Using the library:
      - Grid A* and PreparedGrid: guide/astar.md
      - Thinning: guide/thinning.md
      - AT* re-planning: guide/atstar.md
      - The following stack: guide/follower.md
      - Sensors as they are: sensors.md
      - Planners, baselines and sweeps: guide/planners.md
  - The scenario format: scenarios.md
  - The command line: cli.md
  - The algorithm: algorithm.md
  - Evaluation and results:
      - Results: results.md
      - Every contact counted: contacts.md
      - The evaluation's tables: evaluation.md
      - Tuning: tuning.md
      - The final evaluation's plan: evaluation-plan.md
      - The final evaluation: results-final.md
  - Benchmarks: benchmarks.md
  - Hardening: hardening.md
  - Conventions: conventions.md
  - Contributing:
      - Layout: contributing/layout.md
      - How to test: contributing/testing.md
      - How to add a planner: contributing/planners.md
      - Writing documentation: contributing/docs.md
  - API reference:
      - atstar: api/atstar.md
      - atstar.follow: api/follow.md
      - atstar.sim: api/sim.md
      - atstar.maps: api/maps.md
      - atstar.ros: api/ros.md
      - Frames, plots, statistics, sweeps, data: api/utilities.md
