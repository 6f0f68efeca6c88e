"""An object URDF scaled in size: ``dexhand sweep hold --vary size=0.8:1.2`` (issue 18).

Every length of the file's geometry (box sizes, sphere and cylinder radii, cylinder
lengths, meshes' scale) and every <origin xyz> is multiplied by ``scale``; the mass is
kept (size and mass are separate sweep parameters, ``--vary mass=...`` sets the other)
and the inertia tensor scales with the square of the lengths (I = m * sum of squared
lengths for a body of fixed mass, e.g. a box's m (b^2 + c^2) / 12). The scaled file is
what Simulation loads and what the initial grasp (initial_grasp.py) places the fingers on,
so the grasp finds the object at its simulated size; the controller is not told (tasks
give it the bundled object's name): an object of unknown size, like the unknown payload.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from pathlib import Path

from .world import resolve_object_urdf

_LENGTHS = {"box": ("size",), "sphere": ("radius",), "cylinder": ("radius", "length"),
            "capsule": ("radius", "length"), "mesh": ("scale",)}
_INERTIA = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def _times(text: str, s: float) -> str:
    return " ".join(repr(float(x) * s) for x in text.split())


def scaled_object_urdf(obj: str | os.PathLike, scale: float, directory: str | os.PathLike) -> Path:
    """Write ``obj`` (a bundled name or a .urdf path) scaled by ``scale`` into
    ``directory``; returns the new file's path. A mesh without a scale gets one."""
    if not (math.isfinite(scale) and 0.1 <= scale <= 10.0):
        raise ValueError(f"object size scale must be a finite number in [0.1, 10], got {scale!r}")
    src = resolve_object_urdf(obj)
    tree = ET.parse(src)
    for geometry in tree.iter("geometry"):
        for shape in geometry:
            for attr in _LENGTHS.get(shape.tag, ()):
                if attr in shape.attrib:
                    shape.set(attr, _times(shape.get(attr), scale))
                elif shape.tag == "mesh":
                    shape.set("scale", _times("1 1 1", scale))
    for origin in tree.iter("origin"):
        if "xyz" in origin.attrib:
            origin.set("xyz", _times(origin.get("xyz"), scale))
    for inertia in tree.iter("inertia"):
        for attr in _INERTIA:
            if attr in inertia.attrib:
                inertia.set(attr, repr(float(inertia.get(attr)) * scale * scale))
    out = Path(directory) / f"{src.stem}_x{scale!r}.urdf"
    tree.write(out, xml_declaration=True, encoding="utf-8")
    return out
