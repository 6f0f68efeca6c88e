"""The worked example of seed 000 sec. 7.2, built from ch. 2-6 (the seed's text stops at
ch. 6; sec. 7.2 exists only as titles): a rectangular block held by two fingers on its
side faces under gravity, the hand tilted by theta in the plane of the grasp.

Numbers chosen here (stated in the tests too): block 60 mm wide (contacts at x = -+0.03 m,
normals -+x), mass 0.2 kg at the origin, gravity W (sin theta, -cos theta, 0), mu = 0.5,
fingertip springs 1000 N/m tangential, 2000 and 3000 N/m normal (fingers 1 and 2),
0.05 N m/rad about the normal, planar motion, no twisting limit (2D contacts: types
2 stick, 3 slide, 4 no contact).

By hand (eq. 4.11, 5.9, 6.2): F1 = m_g/2 - 0.4 W sin(theta), F2 = m_g/2 + 0.6 W sin(theta),
tangential W |cos(theta)| / 2 at each; a finger loses contact when its F <= 0 and slides
when W |cos(theta)| / 2 >= mu F. :func:`block_boundaries` gives those four curves.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import SlipGrasp, grasp_force, make_slip_contact

HALF_WIDTH = 0.03  # m
MASS = 0.2  # kg
G = 9.81  # m/s^2
MU = 0.5
K_T = 1000.0  # N/m
K_N = (2000.0, 3000.0)  # N/m
K_TWIST = 0.05  # N m/rad


@dataclass
class BlockExample:
    """The grasp, its unit grasp wrenches (contact frames, m_g = 1) and the weight."""

    grasp: SlipGrasp
    unit_grasp_wrenches: list
    weight: float = MASS * G
    mu: float = MU
    normal_share: tuple = field(default=(K_N[0] / sum(K_N), K_N[1] / sum(K_N)))

    def gravity(self, theta: float) -> np.ndarray:
        """External wrench of gravity at hand tilt ``theta`` (rad), at the centroid."""
        return np.array([self.weight * np.sin(theta), -self.weight * np.cos(theta), 0, 0, 0, 0])


def block_example() -> BlockExample:
    b = HALF_WIDTH
    points = np.array([[-b, 0, 0], [b, 0, 0]])
    normals = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    contacts = [make_slip_contact(points[i], normals[i],
                                  np.array([K_T, K_T, K_N[i], 0, 0, K_TWIST]), MU)
                for i in range(2)]
    unit = grasp_force(points, normals, 1.0).contact_wrenches
    return BlockExample(SlipGrasp(contacts, planar=True), [np.asarray(w) for w in unit])


def block_boundaries(theta, weight: float = MASS * G, mu: float = MU,
                     share=(K_N[0] / sum(K_N), K_N[1] / sum(K_N))) -> dict:
    """Closed-form region boundaries (grasp force magnitude, N) of the block's map:
    ``lift1``/``lift2`` (finger loses contact at or below), ``slide1``/``slide2`` (finger
    slides at or below)."""
    s, c = np.sin(theta), np.abs(np.cos(theta))
    lift1 = 2 * share[0] * weight * s
    lift2 = -2 * share[1] * weight * s
    return {"lift1": lift1, "slide1": lift1 + weight * c / mu,
            "lift2": lift2, "slide2": lift2 + weight * c / mu}


def block_state_closed_form(theta: float, magnitude: float, **kw) -> int:
    """The state code ([c1, c2] -> 10 c1 + c2) by the closed form."""
    b = block_boundaries(theta, **kw)
    c1 = 4 if magnitude <= b["lift1"] else (3 if magnitude <= b["slide1"] else 2)
    c2 = 4 if magnitude <= b["lift2"] else (3 if magnitude <= b["slide2"] else 2)
    return 10 * c1 + c2
