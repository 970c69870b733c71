site_name: shgen
site_description: Spherical-harmonic lighting baked from environment maps into proven shader snippets
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  font: false  # no web fonts: the site needs nothing from the network
  features:
    - navigation.sections
markdown_extensions:
  - tables
  - toc:
      permalink: true
  - admonition
  - pymdownx.superfences
exclude_docs: |
  mutation-records/
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Mathematics: math.md
  - Conventions:
      - Frame, mappings and basis: conventions.md
      - Figures: figures.md
      - Frames and rotation: frames.md
      - Engine profiles: profiles.md
  - The trade:
      - Speed against accuracy: tradeoff.md
      - "Beyond SH: fitted forms": representations.md
      - Error maps: errors.md
      - Preview page: preview.md
  - Extremes: extremes.md
  - Using it:
      - Integration guide: integration.md
      - Pipelines and CI: pipeline.md
      - Security: security.md
      - Command reference: cli.md
  - Proof:
      - Testing: testing.md
      - Mutation testing: mutation.md
      - "Mutation record: second reading": mutation-review.md
      - Benchmarks: benchmarks.md
      - Design: design.md
