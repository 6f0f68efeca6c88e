#!/usr/bin/env python3
"""The constraint state map of the seed 000 sec. 7.2 block (like fig. 7.13) as a PNG:
states over hand tilt theta and grasp force magnitude, with the closed-form boundaries
(dexhand.slip.examples) dashed over it.

Usage: .venv/bin/python scripts/slip_block_map.py [OUT.png]   (default build/slip_block_map.png)
"""

from __future__ import annotations

import sys

import numpy as np

from dexhand import slip
from dexhand.slip.examples import block_boundaries, block_example
from dexhand.slip.plot import plot_constraint_state_map


def main(argv: list[str]) -> int:
    out = argv[1] if len(argv) > 1 else "build/slip_block_map.png"
    ex = block_example()
    thetas = np.linspace(-np.pi / 2, np.pi / 2, 121)
    mags = np.linspace(0.0, 2.5 * ex.weight / ex.mu, 161)
    m = slip.constraint_state_map(ex.grasp, ex.unit_grasp_wrenches, mags,
                                  [ex.gravity(t) for t in thetas])
    deg = np.degrees(thetas)
    curves = {}
    for key in ("lift1", "slide1", "lift2", "slide2"):
        xs = np.array([block_boundaries(t)[key] for t in thetas])
        keep = xs >= 0
        curves[key] = (xs[keep], deg[keep])
    path = plot_constraint_state_map(np.asarray(m.codes), mags, deg, out, curves=curves,
                                     title="seed 000 sec. 7.2 block: constraint state map")
    counts = {int(c): int(n) for c, n in zip(*np.unique(np.asarray(m.codes), return_counts=True))}
    print(f"wrote {path}; cells per state: {counts}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
