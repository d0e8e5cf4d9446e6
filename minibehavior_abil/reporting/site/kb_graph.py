"""A knowledge base's finite-state machine drawn as an SVG graph with matplotlib (no graphviz, nothing loaded).

Nodes are laid out in columns by their distance (in edges) from the initial node, in the order the file
declares them; an edge is an arrow from its source to each of its targets, labelled with its operator and
arguments (a self-loop is a small circle above its node). The initial node has a thick border, accepting nodes
a double one. Text stays text in the SVG (``svg.fonttype: none``), so a page can be searched and the file stays
small.
"""

from __future__ import annotations

import io
from collections import deque
from typing import Any

#: Colours of the drawing (the site's palette: light boxes, dark text).
WRAP = 4
NODE_FILL, NODE_EDGE, ACCEPT_FILL, ARROW, LABEL = "#e8eef7", "#3b5b8c", "#dff3e4", "#555555", "#222222"


def layers(kb: Any) -> dict[str, tuple[int, int]]:
    """Node name -> ``(column, row)``: the column is the BFS distance from ``kb.initial`` (unreachable nodes in
    the last column), the row the node's rank among its column in declaration order; past :data:`WRAP` columns
    the chain goes on in a band below (so a long plan stays readable at page width)."""
    names = [name for name, _ in kb.nodes]
    succ: dict[str, list[str]] = {name: [] for name in names}
    for edge in kb.edges:
        succ[edge.source].extend(t for t in edge.targets if t != edge.source)
    depth = {kb.initial: 0}
    queue = deque([kb.initial])
    while queue:
        node = queue.popleft()
        for nxt in succ[node]:
            if nxt not in depth:
                depth[nxt] = depth[node] + 1
                queue.append(nxt)
    last = max(depth.values(), default=0) + 1
    columns: dict[int, list[str]] = {}
    for name in names:
        columns.setdefault(depth.get(name, last), []).append(name)
    height = max(len(members) for members in columns.values()) + 1  # a band's rows, and a gap
    return {
        name: (col % WRAP, (col // WRAP) * height + row)
        for col, members in columns.items()
        for row, name in enumerate(members)
    }


def _label(edge: Any) -> str:
    args = ", ".join(name for name, _ in edge.args)
    return f"{edge.operator}({args})"


def draw_svg(kb: Any) -> bytes:
    """The SVG of ``kb`` (a :class:`~minibehavior_abil.spec.knowledge.kb.KnowledgeBase`), deterministic bytes."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch

    where = layers(kb)
    cols = max(c for c, _ in where.values()) + 1
    rows = max(r for _, r in where.values()) + 1
    dx, dy = 3.2, 1.6
    pos = {name: (c * dx, -r * dy) for name, (c, r) in where.items()}
    fig, ax = plt.subplots(figsize=(max(4.0, 2.3 * cols + 1.5), max(2.2, 1.25 * rows + 1.2)))
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "kb"}):
        boxes = {}
        for name, (x, y) in pos.items():
            accepting = name in kb.accepting
            boxes[name] = ax.text(
                x,
                y,
                name,
                ha="center",
                va="center",
                fontsize=9,
                color=LABEL,
                zorder=3,
                bbox={
                    "boxstyle": "round,pad=0.45",
                    "fc": ACCEPT_FILL if accepting else NODE_FILL,
                    "ec": NODE_EDGE,
                    "lw": 2.6 if name == kb.initial else 1.0,
                    "linestyle": "--" if accepting and name != kb.initial else "-",
                },
            )
        seen: dict[tuple[str, str], int] = {}
        for edge in kb.edges:
            for target in edge.targets:
                count = seen.get((edge.source, target), 0)
                seen[(edge.source, target)] = count + 1
                (x0, y0), (x1, y1) = pos[edge.source], pos[target]
                if target == edge.source:
                    ax.annotate(
                        "",
                        xy=(x0 + 0.25, y0 + 0.22),
                        xytext=(x0 - 0.25, y0 + 0.22),
                        arrowprops={
                            "arrowstyle": "-|>",
                            "color": ARROW,
                            "connectionstyle": f"arc3,rad=-{1.6 + 0.4 * count}",
                        },
                        zorder=1,
                    )
                    ax.text(x0, y0 + 0.62 + 0.3 * count, _label(edge), ha="center", fontsize=7, color=ARROW)
                    continue
                rad = 0.15 + 0.2 * count if x1 <= x0 else 0.1 * count
                arrow = FancyArrowPatch(
                    (x0, y0),
                    (x1, y1),
                    arrowstyle="-|>",
                    mutation_scale=12,
                    color=ARROW,
                    connectionstyle=f"arc3,rad={rad}",
                    patchA=boxes[edge.source].get_bbox_patch(),
                    patchB=boxes[target].get_bbox_patch(),
                    zorder=2,
                )
                ax.add_patch(arrow)
                mx, my = (x0 + x1) / 2, (y0 + y1) / 2 + (0.28 if y0 == y1 else 0.0) + 0.25 * count
                ax.text(mx, my, _label(edge), ha="center", va="bottom", fontsize=7, color=ARROW, zorder=4)
        ax.set_xlim(-1.4, (cols - 1) * dx + 1.4)
        ax.set_ylim(-(rows - 1) * dy - 0.8, 1.3)
        ax.axis("off")
        fig.tight_layout()
        out = io.BytesIO()
        fig.savefig(out, format="svg", metadata={"Date": None, "Creator": None})
    plt.close(fig)
    return out.getvalue()
