"""A constraint state map as a PNG (like seed 000 fig. 7.13): the state of each cell of a
grid of external wrenches (rows, e.g. the hand tilt) and grasp force magnitudes (columns),
coloured by state, with optional closed-form boundary curves and marked points."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_constraint_state_map(codes, x, y, path, *, xlabel="grasp force magnitude m_g (N)",
                              ylabel="hand tilt theta (deg)", title="constraint state map",
                              curves=None, marks=None) -> Path:
    """Write the map ``codes`` (len(y) x len(x) state codes) to ``path``.

    ``curves``: {label: (xs, ys)} lines drawn over the map (e.g. closed-form boundaries);
    ``marks``: {label: (xs, ys)} or {label: (xs, ys, fmt)} points (e.g. simulated runs;
    fmt a matplotlib format string, default "k.")."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    codes = np.asarray(codes)
    states = sorted(set(int(c) for c in codes.ravel()))
    index = {c: i for i, c in enumerate(states)}
    img = np.vectorize(index.get)(codes)
    cmap = ListedColormap(plt.get_cmap("tab10").colors[: max(len(states), 1)])
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.pcolormesh(x, y, img, cmap=cmap, shading="nearest", vmin=-0.5, vmax=len(states) - 0.5)
    for c in states:
        ax.plot([], [], "s", color=cmap(index[c]), label="[" + ", ".join(str(c)) + "]")
    for label, (xs, ys) in (curves or {}).items():
        ax.plot(xs, ys, "k--", lw=1)
    for label, mark in (marks or {}).items():
        xs, ys, fmt = mark if len(mark) == 3 else (*mark, "k.")
        ax.plot(xs, ys, fmt, label=label)
    ax.set_xlim(min(x), max(x))
    ax.set_ylim(min(y), max(y))
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, title="state")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return path
