#!/usr/bin/env python3
"""Constraint state maps of the seed 000 ch. 7 examples as PNGs (like fig. 7.13 and 7.19):
the sec. 7.2 block (states over hand tilt and grasp force magnitude, closed-form
boundaries dashed over it) and the sec. 7.3 can (states over the grasp force focus's x and
the magnitude), and the ch. 8 can spinning between two fingers (states over the fingers'
offset from the centroid and the magnitude; like fig. 8.4). Both built in dexhand.slip.examples, numbers stated there.

Usage: .venv/bin/python scripts/slip_maps.py [OUTDIR]   (default build/); writes
slip_block_map.png, slip_can_map.png and slip_spin_map.png and prints the cells per state.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from dexhand import slip
from dexhand.slip.examples import block_boundaries, block_example, can_example, spin_example
from dexhand.slip.plot import plot_constraint_state_map


def block_map(out: Path) -> dict:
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
    plot_constraint_state_map(np.asarray(m.codes), mags, deg, out, curves=curves,
                              title="seed 000 sec. 7.2 block: constraint state map")
    return {int(c): int(n) for c, n in zip(*np.unique(np.asarray(m.codes), return_counts=True))}


def can_map(out: Path) -> dict:
    ex = can_example()
    xs = np.linspace(-0.012, 0.012, 49)
    mags = np.linspace(0.0, 12.0, 121)
    codes = np.zeros((len(xs), len(mags)), dtype=int)
    for j, xg in enumerate(xs):
        focus = [xg, 0.0, 0.0]
        m = slip.constraint_state_map(ex.grasp, ex.unit_grasp_wrenches(focus), mags,
                                      [ex.external_wrench()])
        codes[j] = np.asarray(m.codes)[0]
    plot_constraint_state_map(codes, mags, 1000 * xs, out, ylabel="grasp force focus x_g (mm)",
                              title="seed 000 sec. 7.3 can, three fingers: constraint state map")
    return {int(c): int(n) for c, n in zip(*np.unique(codes, return_counts=True))}


def spin_map(out: Path) -> dict:
    offsets = np.linspace(0.0, 0.004, 41)
    mags = np.linspace(0.0, 60.0, 121)
    codes = np.zeros((len(offsets), len(mags)), dtype=int)
    twist_curve = []
    for j, e in enumerate(offsets):
        ex = spin_example(e)
        m = slip.constraint_state_map(ex.grasp, ex.unit_grasp_wrenches, mags, [ex.external_wrench()])
        codes[j] = np.asarray(m.codes)[0]
        twist_curve.append(ex.boundaries()["twist"])
    ex = spin_example()
    curves = {"slide": (np.full(2, ex.boundaries()["slide"]), [0.0, 4.0]),
              "twist": (np.array(twist_curve), 1000 * offsets)}
    plot_constraint_state_map(codes, mags, 1000 * offsets, out, curves=curves,
                              ylabel="offset e of the fingers from the centroid (mm)",
                              title="ch. 8: a can spinning between two fingers")
    return {int(c): int(n) for c, n in zip(*np.unique(codes, return_counts=True))}


def main(argv: list[str]) -> int:
    outdir = Path(argv[1] if len(argv) > 1 else "build")
    for name, fn in (("slip_block_map.png", block_map), ("slip_can_map.png", can_map),
                     ("slip_spin_map.png", spin_map)):
        counts = fn(outdir / name)
        print(f"wrote {outdir / name}; cells per state: {counts}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
