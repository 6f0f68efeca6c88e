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


# --- sec. 7.3: three fingers grasping a can -----------------------------------------
# Numbers chosen here: a soda can, radius 0.033 m, mass 0.35 kg, its axis vertical (z) and
# its centroid at the origin; three soft fingertips in the plane z = 0 at 90, 210 and 330
# degrees, normals radial outward; mu = 0.8; the Salisbury fingertip of sec. 6.3 (E =
# 40,000 psi, Poisson 0.45, R = 0.5 in) for the twisting limit beta (eq. 6.18); springs
# 1500 N/m tangential, 2500 N/m normal, 0.05 N m/rad about the normal. External wrench:
# gravity -z plus a torque TAU about the axis (a free finger, sec. 3.3.3).
#
# By hand: gravity and the torque load only the tangential springs, equally by symmetry
# (W/3 up, TAU / (3 r) against the torque); the grasp force of focus x_g and magnitude m_g
# puts m_i along the unit vector u_i from contact i to the focus, with m_i proportional to
# lambda_i |d_i| (lambda the focus's barycentric coordinates: sum lambda_i (x_i - x_g) = 0
# makes sum m_i u_i = 0). So F_i = -m_i u_i . n_i and the tangential force is
# |(-TAU / (3 r) + m_i u_i . t_i, W / 3)| with t_i = z x n_i (the springs' share of the
# torque opposes it); no moment about a normal, so a
# pressing finger that does not slide is a soft finger (type 1).
CAN_RADIUS = 0.033  # m
CAN_MASS = 0.35  # kg
CAN_MU = 0.8
CAN_TAU = 0.02  # N m
CAN_ANGLES = np.radians([90.0, 210.0, 330.0])


@dataclass
class CanExample:
    grasp: SlipGrasp
    points: np.ndarray
    normals: np.ndarray
    weight: float = CAN_MASS * G
    mu: float = CAN_MU
    tau: float = CAN_TAU

    def external_wrench(self) -> np.ndarray:
        return np.array([0, 0, -self.weight, 0, 0, self.tau])

    def unit_grasp_wrenches(self, focus) -> list:
        return [np.asarray(w) for w in grasp_force(self.points, self.normals, 1.0,
                                                   np.asarray(focus, dtype=float)).contact_wrenches]


def can_example() -> CanExample:
    from . import LocalSurface, hertz_twisting_coefficient

    inch, psi = 0.0254, 4.4482216152605 / 0.0254**2
    beta = hertz_twisting_coefficient(CAN_MU, 0.5 * inch, 40000 * psi, 0.45)
    normals = np.stack([np.cos(CAN_ANGLES), np.sin(CAN_ANGLES), np.zeros(3)], axis=1)
    points = CAN_RADIUS * normals
    contacts = []
    for p, n in zip(points, normals):
        # The can's side: a cylinder about z; its axis in each contact frame's tangent plane.
        from . import contact_frame
        zc = contact_frame(p, n).rotation.T @ np.array([0.0, 0.0, 1.0])
        contacts.append(make_slip_contact(p, n, np.array([1500.0, 1500.0, 2500.0, 0, 0, 0.05]),
                                          CAN_MU, beta, LocalSurface.cylinder(CAN_RADIUS, zc[:2])))
    return CanExample(SlipGrasp(contacts), points, normals)


def can_state_closed_form(ex: CanExample, focus, magnitude: float) -> tuple[int, float]:
    """The state code and the distance (N) of the cell to the nearest region boundary."""
    x = ex.points
    focus = np.asarray(focus, dtype=float)
    # Barycentric coordinates of the focus in the contacts' triangle (z = 0).
    A = np.vstack([x[:, :2].T, np.ones(3)])
    lam = np.linalg.solve(A, np.array([focus[0], focus[1], 1.0]))
    d = np.linalg.norm(focus - x, axis=1)
    m = magnitude * lam * d / np.sum(lam * d)
    digits, margin = [], np.inf
    for i in range(3):
        u = (focus - x[i]) / d[i]
        n = ex.normals[i]
        t = np.cross([0, 0, 1.0], n)
        F = -m[i] * (u @ n)
        # The springs balance the torque: -TAU / (3 r) along t_i at each finger.
        T = np.hypot(-ex.tau / (3 * CAN_RADIUS) + m[i] * (u @ t), ex.weight / 3)
        margin = min(margin, abs(F), abs(T - ex.mu * F))
        digits.append(4 if F <= 0 else (3 if T >= ex.mu * F else 1))
    return 100 * digits[0] + 10 * digits[1] + digits[2], margin


# --- ch. 8: the Salisbury hand letting a can spin between two fingers --------------
# Numbers chosen here: the soda can of sec. 7.3 (radius 0.033 m, 0.35 kg) with its axis
# along y, pinched by two soft fingertips across its diameter on the x axis, at a distance
# e (SPIN_OFFSET, along the can's axis) from its centroid; gravity -z. The Salisbury
# fingertip (sec. 6.3) at mu = 0.8 sets beta (eq. 6.18). Springs 1500 N/m tangential,
# 2500 N/m normal, 0.05 N m/rad about the normal (equal at both fingers).
#
# By hand: about the contact line (x, through y = e) gravity is the force -W z plus the
# moment e W about x; the tangential z springs carry W/2 each, the two equal torsional
# springs (about the normals -+x) carry e W / 2 each, and the squeeze gives F = m_g / 2.
# So a finger slides when W/2 >= mu m_g/2 (m_g <= W / mu) and otherwise twists when
# e W / 2 >= beta (m_g/2)^(4/3) (m_g <= 2 (e W / (2 beta))^(3/4)): in that band both are
# point contacts with friction ([2, 2]) and eq. 3.2 leaves one twist, the spin about the
# contact line; above it both are soft fingers ([1, 1]) and the can is held.
SPIN_OFFSET = 0.002  # m


@dataclass
class SpinExample:
    grasp: SlipGrasp
    unit_grasp_wrenches: list
    beta: float
    offset: float = SPIN_OFFSET
    weight: float = CAN_MASS * G
    mu: float = CAN_MU

    def external_wrench(self) -> np.ndarray:
        return np.array([0, 0, -self.weight, 0, 0, 0.0])

    def boundaries(self) -> dict:
        """Closed-form grasp force magnitudes (N): 'slide' (both slide at or below) and
        'twist' (both twist at or below)."""
        return {"slide": self.weight / self.mu,
                "twist": 2 * (self.offset * self.weight / (2 * self.beta)) ** 0.75}


def spin_example(offset: float = SPIN_OFFSET) -> SpinExample:
    from . import hertz_twisting_coefficient

    inch, psi = 0.0254, 4.4482216152605 / 0.0254**2
    beta = hertz_twisting_coefficient(CAN_MU, 0.5 * inch, 40000 * psi, 0.45)
    # The object frame at the can's centroid; the contacts at y = -offset.
    points = np.array([[-CAN_RADIUS, -offset, 0.0], [CAN_RADIUS, -offset, 0.0]])
    normals = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    k = np.array([1500.0, 1500.0, 2500.0, 0, 0, 0.05])
    contacts = [make_slip_contact(points[i], normals[i], k, CAN_MU, beta) for i in range(2)]
    unit = [np.asarray(w) for w in grasp_force(points, normals, 1.0).contact_wrenches]
    return SpinExample(SlipGrasp(contacts), unit, beta, offset)
