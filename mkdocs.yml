# The documentation site: `make docs` builds it into site/ with `mkdocs build --strict`
# (tests/test_docs.py builds it too). The pages are the Markdown files of docs/ listed in
# `nav`; docs/ also holds committed study results (figures, tables, JSON) that commands
# re-make, which the pages link to and show. Every .md file under docs/ must be in the nav:
# validation turns a page outside it into a warning, and --strict into a failure.
site_name: fdi-drake
site_description: Model-based fault detection and isolation (NS-AID, MB-FD, QS-FI) for vehicles and robots, on Drake's systems framework
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - toc.follow

exclude_docs: |
  /hooks/

validation:
  omitted_files: warn
  not_found: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

hooks:
  - docs/hooks/site_hooks.py

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: ["."]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2
            show_signature_annotations: true

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The method: method.md
  - Writing a scenario: scenarios.md
  - Writing a model: models.md
  - Commissioning a new vehicle: commissioning.md
  - Studies:
      - The paper's 3-DOF study: studies/paper-3dof.md
      - The 3-DOF study at DVL-grade noise: studies/noisy-3dof.md
      - "BlueROV2 Heavy: noise-free": studies/bluerov2.md
      - "BlueROV2 Heavy: noisy and sampled": studies/bluerov2-noisy.md
      - "REMUS 100 from its logs": studies/remus100.md
  - Estimators and robust adaptation: estimators.md
  - Calibration: calibration.md
  - Recorded logs: recorded-logs.md
  - Campaigns: campaigns.md
  - Plant mismatch: plant-mismatch.md
  - Performance: performance.md
  - CLI reference: cli.md
  - Python API:
      - api/index.md
      - Models: api/models.md
      - FDI algorithms: api/fdi.md
      - Drake systems: api/systems.md
      - Scenarios: api/config.md
      - Application: api/app.md
  - Code layout: layout.md
  - Committed result tables:
      - results/index.md
      - "Paper 3-DOF: isolability": isolability/isolability.md
      - "Noisy 3-DOF: Monte Carlo": noisy/montecarlo/metrics.md
      - "Noisy 3-DOF: isolability": noisy/isolability/isolability.md
      - "Noisy 3-DOF: baselines": noisy/baselines/metrics.md
      - "Noisy 3-DOF: noise levels": noisy/noise_levels/metrics.md
      - "Noisy 3-DOF: current speeds": noisy/current_speeds/metrics.md
      - "Noisy 3-DOF: dead zone": noisy/deadzone/montecarlo/metrics.md
      - "BlueROV2: isolability": isolability_bluerov2/isolability.md
      - "BlueROV2: isolability, offsets 0.5": isolability_bluerov2/offsets_0.5/isolability.md
      - "BlueROV2 noisy: Monte Carlo": bluerov2/noisy/montecarlo/metrics.md
      - "BlueROV2 sampled: Monte Carlo": bluerov2/sampled/montecarlo/metrics.md
      - "BlueROV2: baselines side by side": bluerov2/baselines/metrics.md
      - "REMUS 100: the fault logs": remus100/fault_logs.md
      - "REMUS 100: leave one out": remus100/leave_one_out.md
      - "REMUS 100: the twin logs": remus100/twin_logs.md
      - "BlueROV2 baselines: NS-AID": bluerov2/baselines/nsaid/metrics.md
      - "BlueROV2 baselines: RLS": bluerov2/baselines/rls/metrics.md
      - "BlueROV2 baselines: EKF": bluerov2/baselines/ekf/metrics.md
      - "Real 3-DOF: Monte Carlo": real/paper_3dof/montecarlo/metrics.md
      - "Real 3-DOF: mismatch sweep": real/paper_3dof/sweep/sweep.md
      - "Real 3-DOF: NS-AID, RLS, EKF side by side": real/paper_3dof/baselines/metrics.md
      - "Real 3-DOF baselines: RLS": real/paper_3dof/baselines/rls/metrics.md
      - "Real 3-DOF baselines: EKF": real/paper_3dof/baselines/ekf/metrics.md
      - "3-DOF, a plant nobody tuned for: Monte Carlo": real/other_3dof/montecarlo/metrics.md
      - "Real BlueROV2: Monte Carlo": real/bluerov2/montecarlo/metrics.md
