"""Graphviz text of built Diagrams, stable across runs so it can be committed, and its SVG."""

import re
import shutil
import subprocess
from pathlib import Path

from ppc_drake.output.files import write_text

_ID = re.compile(r"(digraph _|clusters?|\bs)(\d+)")


def stable_graphviz(diagram):
    """The Diagram's Graphviz text made a function of the Diagram alone, for committing.

    Drake names Graphviz nodes by system id, a process-wide counter, and lists a block's edges in
    an order that varies from run to run; so ids are renumbered in order of appearance (nodes
    come before edges) and each block's run of edges is sorted.
    """
    mapping = {}

    def renumber(match):
        number = mapping.setdefault(match.group(2), len(mapping) + 1)
        return f"{match.group(1)}{number}"

    lines, edges = [], []
    for line in _ID.sub(renumber, diagram.GetGraphvizString()).splitlines():
        if " -> " in line:
            edges.append(line)
            continue
        lines += sorted(edges) + [line]
        edges = []
    return "\n".join(lines + sorted(edges)) + "\n"


def write_graphviz(diagrams, out_dir):
    """Write <name>.dot (and .svg where Graphviz's `dot` exists) for each name -> Diagram;
    return the paths written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, diagram in diagrams.items():
        dot_path = out / f"{name}.dot"
        write_text(dot_path, stable_graphviz(diagram))
        written.append(dot_path)
        if shutil.which("dot"):
            svg_path = dot_path.with_suffix(".svg")
            subprocess.run(["dot", "-Tsvg", str(dot_path), "-o", str(svg_path)], check=True)
            written.append(svg_path)
    return written
