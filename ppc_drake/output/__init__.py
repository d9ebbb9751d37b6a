"""Writing results: atomic files, CSV and JSON, provenance, figures, Graphviz text, Markdown
tables and the Meshcat recording. Imports models/ at most (tests/test_layers.py checks it)."""
