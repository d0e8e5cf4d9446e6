"""The documentation site: its pages generated from the checkout, built with mkdocs-material (docs/site.md).

``build`` assembles the sources and runs the strict build (``abil-bench docs build``); ``task_pages`` writes a
page and pictures per task, ``learner_pages`` a page per learner, ``kb_graph`` draws a knowledge base as SVG.
"""
