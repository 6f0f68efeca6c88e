"""The pinch analysis of issue 16 (controlled_pinch.py): two contacts on one line, the
soft finger's twisting limit as the simulator has it.

Where the expected values come from: the closed form of the two boundaries (the slide
when half the weight passes mu F, W / (2 mu); the spin when the weight's moment about the
pinch line passes both contacts' twisting limits, m g d / (2 c)); pybullet's own dynamics
for Bullet's twisting law (a sphere on a box, the torque ramped until it spins); seed
000 eq. 6.19 for the Salisbury fingertip.
"""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from dexhand.tasks import controlled_pinch as cp

W = 0.38 * 9.81  # the can's weight (N)


def can_pinch(d=0.001, mu=0.5, c=2.5e-4, F=10.0):
    """Thumb and middle 34 mm either side of the centre of mass, the pinch line d off it
    along palm y (the can's axis), weight along palm -z."""
    return cp.PinchGrasp(np.array([[-0.034, -d, 0], [0.034, -d, 0]]),
                         np.array([[-1.0, 0, 0], [1.0, 0, 0]]), np.array([F, F]), F, mu, c,
                         np.array([0, 0, -W, 0, 0, 0]))


@pytest.mark.parametrize("d, mu, c", [(0.001, 0.5, 2.5e-4), (0.0015, 0.6, 3e-4)])
def test_the_spin_band_is_the_closed_form(d, mu, c):
    ints = cp.state_intervals(can_pinch(d, mu, c), 0.3, 15.0)
    slide, spin = W / (2 * mu), W * d / (2 * c)
    assert [s for _, _, s in ints] == [(3, 3), (2, 2), (1, 1)]
    assert ints[0][1] == pytest.approx(slide, abs=2 * cp.BISECT_N)
    assert ints[1][1] == pytest.approx(spin, abs=2 * cp.BISECT_N)
    # In the band the motion is the one twist: the rotation about the pinch line (palm x),
    # in the sense that lowers the centre of mass: v = w x (c - p) along -z.
    pr = cp.predict_pinch(can_pinch(d, mu, c), 0.5 * (slide + spin))
    assert pr.state == (2, 2) and pr.outcome == "unique"
    w = pr.twist[3:] / np.linalg.norm(pr.twist[3:])
    np.testing.assert_allclose(w, [-1, 0, 0], atol=1e-9)
    np.testing.assert_allclose(pr.twist[:3] / np.linalg.norm(pr.twist[3:]), [0, 0, -d], atol=1e-9)
    assert cp.predict_pinch(can_pinch(d, mu, c), 1.05 * spin).outcome == "held"


def test_a_pinch_line_off_the_normals_spins_about_itself():
    # The middle 11 mm further along the can's axis than the thumb: the pinch line is 9 deg
    # off the contact normals and 4.5 mm from the centre of mass. The one motion of [2, 2]
    # is the rotation about the line through both contacts (the finite-motion check uses
    # the exact screw displacement; the seed's first-order one read it as blocked).
    m = can_pinch()
    m.points[1, 1] += 0.011
    pr = cp.predict_pinch(m, 8.0)
    assert pr.state == (2, 2) and pr.outcome == "unique"
    line = (m.points[1] - m.points[0]) / np.linalg.norm(m.points[1] - m.points[0])
    w = pr.twist[3:] / np.linalg.norm(pr.twist[3:])
    assert abs(w @ line) == pytest.approx(1.0, abs=1e-9)
    for pt in m.points:  # both contact points are on the axis: no velocity there
        assert np.linalg.norm(pr.twist[:3] + np.cross(pr.twist[3:], pt)) < 1e-9


def test_the_pinch_line_through_the_centre_of_mass_never_spins():
    ints = cp.state_intervals(can_pinch(d=0.0), 0.3, 15.0)
    assert [s for _, _, s in ints] == [(3, 3), (1, 1)]


def _spin_onset(s_a, mu_a, s_b, mu_b, mass=1.0):
    """The torque (N m) at which a sphere (r 11 mm, spinning s_a, lateral mu_a) resting on
    a box (s_b, mu_b) under its weight first turns about the normal: pybullet's own."""
    c = p.connect(p.DIRECT)
    try:
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        p.setTimeStep(1e-3, physicsClientId=c)
        p.setPhysicsEngineParameter(numSolverIterations=50, physicsClientId=c)
        box = p.createMultiBody(0, p.createCollisionShape(p.GEOM_BOX, halfExtents=[.1, .1, .01],
                                                          physicsClientId=c), physicsClientId=c)
        p.changeDynamics(box, -1, lateralFriction=mu_b, spinningFriction=s_b, physicsClientId=c)
        sph = p.createMultiBody(mass, p.createCollisionShape(p.GEOM_SPHERE, radius=0.011,
                                                             physicsClientId=c),
                                basePosition=[0, 0, 0.021], physicsClientId=c)
        p.changeDynamics(sph, -1, lateralFriction=mu_a, spinningFriction=s_a,
                         rollingFriction=0, physicsClientId=c)
        for _ in range(300):
            p.stepSimulation(physicsClientId=c)
        for tau in np.arange(0.5, 1.5, 0.01) * (s_a * mu_b + s_b * mu_a) * mass * 9.81:
            p.resetBaseVelocity(sph, [0, 0, 0], [0, 0, 0], physicsClientId=c)
            for _ in range(200):
                p.applyExternalTorque(sph, -1, [0, 0, tau], p.WORLD_FRAME, physicsClientId=c)
                p.stepSimulation(physicsClientId=c)
            if p.getBaseVelocity(sph, physicsClientId=c)[1][2] > 0.1:
                return tau
        return float("nan")
    finally:
        p.disconnect(c)


@pytest.mark.parametrize("s_a, mu_a, s_b, mu_b", [(3e-4, 1.0, 1e-4, 0.5), (1e-4, 0.8, 5e-4, 0.4)])
def test_bullets_twisting_limit_is_what_the_prediction_uses(s_a, mu_a, s_b, mu_b):
    # The prediction's c (simulator_friction): s_a mu_b + s_b mu_a, the limit c F_n.
    expected = (s_a * mu_b + s_b * mu_a) * 9.81
    assert _spin_onset(s_a, mu_a, s_b, mu_b) == pytest.approx(expected, rel=0.03)


def test_the_simulators_can_friction():
    from dexhand.sim import Simulation

    with Simulation(object="soda_can", seed=0) as sim:
        mu, c = cp.simulator_friction(sim)
    # soda_can.urdf: lateral 0.5, spinning 1e-4; the fingertip rubber 1.0, 3e-4.
    assert mu == pytest.approx(0.5) and c == pytest.approx(1e-4 * 1.0 + 3e-4 * 0.5)


def test_the_salisbury_hertz_limit_is_eq_6_19():
    lb, inlb = 4.448222, 0.1129848
    for F_lb in (0.5, 1.0, 4.0):
        assert cp.hertz_salisbury_limit(F_lb * lb) == pytest.approx(
            1.15e-2 * F_lb ** (4 / 3) * inlb, rel=0.02)
