# The documentation site. Build it with `abil-bench docs build` (docs/site.md): that command writes the pages
# (build/site-src: the README, docs/, leaderboard/ and the generated task, learner and API pages) and then
# builds this configuration with the navigation it computes. Everything the pages load is in the site itself:
# no web font (font: false), no CDN script, no analytics.
site_name: minibehavior-abil
site_description: Mini-BEHAVIOR household tasks as data, experts, and BC / DT / ABIL learners.
docs_dir: build/site-src
site_dir: build/site
strict: true
use_directory_urls: false  # the built folder also works opened from disk

theme:
  name: material
  font: false
  palette:
    scheme: default
    primary: indigo
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy

markdown_extensions:
  - attr_list
  - tables
  - admonition
  - md_in_html
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            separate_signature: true
            show_signature_annotations: true
            heading_level: 2
            docstring_options:
              warn_unknown_params: false
              warn_missing_types: false

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  not_found: warn
  anchors: warn

extra:
  generator: false  # no "Made with Material" link to another host
