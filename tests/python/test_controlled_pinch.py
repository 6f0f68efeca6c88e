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


def pen_pinch(F=3.0, mu=0.4, c=2.2e-4, pull=1.0):
    """Thumb and middle touching the pen 4.5 mm either side of its axis (palm y), the pen
    pulled, and pulled by gravity (the wrist turned by eq. 3.7), along palm -y."""
    L = pull + 0.01 * 9.81
    return cp.PinchGrasp(np.array([[-0.0045, 0, 0], [0.0045, 0, 0]]),
                         np.array([[-1.0, 0, 0], [1.0, 0, 0]]), np.array([F, F]), F, mu, c,
                         np.array([0, -L, 0, 0, 0, 0]))


def test_the_pens_slide_band_is_the_closed_form():
    # Half the load along the axis passes mu F at each contact: L / (2 mu). Below it both
    # contacts slide, [3, 3]; above, held (the pen's axis through both contacts: no moment).
    m = pen_pinch()
    ints = cp.state_intervals(m, 0.3, 3.0)
    L = 1.0 + 0.01 * 9.81
    assert [s for _, _, s in ints] == [(3, 3), (1, 1)]
    assert ints[0][1] == pytest.approx(L / (2 * 0.4), abs=2 * cp.BISECT_N)
    # Eq. 3.2 leaves more than one twist (two frictionless points: the slide, and turns that
    # the load does no work on); the predicted one is the preferred translation, the load.
    pr = cp.predict_pinch(m, 1.0)
    assert pr.state == (3, 3) and pr.outcome == "multiple"
    np.testing.assert_allclose(pr.twist, [0, -1, 0, 0, 0, 0], atol=1e-12)


def test_the_preferred_translation_drops_the_loads_part_along_the_normals():
    from dexhand import slip

    # Closed form: two frictionless points with normals +-x permit the translations with
    # v_x = 0 (eq. 2.25-2.27: v_x > 0 is contrary to one, v_x < 0 to the other); the most
    # work per unit speed is on the load's projection onto that plane.
    m = pen_pinch()
    g, gw = cp.slip_grasp_at(m, 1.0)
    types = [slip.ContactType.POINT_WITHOUT_FRICTION] * 2
    cone = slip.grasp_permissible_twists(g, types)
    load = np.array([0.3, -1.0, 0.2, 0, 0, 0])
    v = cp.preferred_translation(cone, load)
    np.testing.assert_allclose(v, np.array([0, -1.0, 0.2, 0, 0, 0]) / np.hypot(1.0, 0.2),
                               atol=1e-12)
    # Point contacts with friction ([2, 2]) permit no translation but along the normals,
    # which is contrary to one of them: none preferred.
    cone = slip.grasp_permissible_twists(g, [slip.ContactType.POINT_WITH_FRICTION] * 2)
    assert cp.preferred_translation(cone, load) is None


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


# --- The posture: the tendons' bound on the push against the can's spin onset ---------

def _bound_by_bisection(hand, finger, q, normal, tangential):
    """The same bound from the allocator's own 'within limits' flag, bisected: a second
    route to HYBRID's closed form (hybrid_force_scale)."""
    import dexhand

    al = dexhand.TendonAllocator(hand)
    fi = hand.finger_index(finger)
    J = np.asarray(hand.fingertip_jacobian(finger, q))[:3]
    g = np.asarray(hand.gravity(q))[4 * fi:4 * fi + 4]
    lo, hi = 0.0, 100.0
    for _ in range(60):
        F = 0.5 * (lo + hi)
        tau = np.zeros(hand.num_joints)
        tau[4 * fi:4 * fi + 4] = g + J.T @ (F * np.asarray(normal) + np.asarray(tangential))
        lo, hi = (F, hi) if al.allocate(tau)[1] else (lo, F)
    return lo


def test_thumb_and_index_can_press_past_the_cans_spin_onset():
    import dexhand

    hand = dexhand.utah_mit_hand()
    om = dexhand.ObjectModel.bundled("soda_can")
    po = cp.PINCH_OBJECTS["soda_can"]
    # The closed-form onset m g d / (2 c), c of the bundled can on the fingertip rubber
    # (test_the_simulators_can_friction): 6.7 N at d = 0.9 mm.
    onset = om.mass * 9.81 * abs(po.offset_m) / (2 * (1e-4 * 1.0 + 3e-4 * 0.5))
    tang = np.array([0.0, 0.0, 0.5 * om.mass * 9.81])  # each finger carries half the weight
    bounds = {}
    for pp in (cp.THUMB_INDEX, cp.THUMB_MIDDLE):
        q, _, _ = cp.pinch_placement(hand, om, po.offset_m, 0, pp)
        for f, push in zip(pp.fingers, ([1.0, 0, 0], [-1.0, 0, 0])):
            b = cp.normal_force_bound(hand, f, q, push, tang)
            assert b == pytest.approx(_bound_by_bisection(hand, f, q, push, tang), abs=1e-9)
            bounds[pp.name, f] = b
    # Thumb-index: both above the onset and the task's hold grip (9.25 N and 13.3 N, the
    # posture search of controlled_pinch.THUMB_INDEX); thumb-middle: the middle is not.
    assert min(bounds["thumb-index", "thumb"], bounds["thumb-index", "index"]) > \
        po.default_hold_n > onset
    assert bounds["thumb-middle", "middle"] < onset


def test_onset_lag_is_the_integrated_slip():
    # Past the onset the net torque is 2 c dF(t) = 2 c r t: integrate I w' = 2 c r t to the
    # threshold, numerically, against the closed form sqrt(threshold I r / c).
    I, r, c, th = 5.75e-4, 3.6, 2.5e-4, 0.1
    dt, w, t = 1e-6, 0.0, 0.0
    while w < th:
        w += 2 * c * r * t / I * dt
        t += dt
    assert cp.onset_lag(th, I, r, c) == pytest.approx(r * t, rel=1e-4)


# --- On the hand (pybullet) -------------------------------------------------------------

@pytest.fixture(scope="module")
def can_run():
    return cp.run_controlled_pinch(object="soda_can", seed=0)


def test_the_can_spins_about_the_pinch_line_at_the_predicted_grip(can_run):
    r = can_run
    assert r.posture == "thumb-index" and r.fingers == ("thumb", "index")
    # The band's top: the two contacts share the weight's moment M about the pinch line in
    # halves (equal twisting stiffness), and both twist once the larger contact force's
    # limit c F is below M / 2 (the closed form of test_the_spin_band_is_the_closed_form).
    # The weight's part along the pinch line (-0.015 N here: the line 0.2 deg off level)
    # adds to the first contact and takes from the second, half each. Measured: 2 c F =
    # 1.00046 M with it (1.0018 M without) before the command shaper's per-finger rate
    # limit; after it the can rests in a slightly different pose, the line load is
    # -0.032 N, and 2 c F = 1.00106 M with it, 1.0042 M without. What is left is what the
    # closed form leaves out and the exact cone arithmetic keeps (the normals' tilt off
    # the line). The bound, 2e-3, is about twice that residual and half of what leaving
    # the line load out makes.
    F1, F2 = r.onset_forces_n
    F = max(F1 - 0.5 * r.line_load_n, F2 + 0.5 * r.line_load_n)
    assert 2 * r.twist_coefficient_m * F == pytest.approx(r.gravity_moment_nm, rel=2e-3)
    assert r.predicted_state == (2, 2) and r.simulated_state == (2, 2) and not r.unwanted_slip
    # Simulated onset: the grip at which the rate passes 0.1 rad/s for good lags the onset
    # by onset_lag (closed form, 0.92 N here), within ONSET_TOL_REL either side (seeds 0-3:
    # 5.20/4.81, 5.31/4.60, 5.30/4.79, 5.14/4.82 N predicted/simulated, measured).
    tol = cp.ONSET_TOL_REL * r.predicted_onset_n
    assert r.predicted_onset_n - r.onset_lag_n - tol <= r.onset_n <= r.predicted_onset_n + tol
    # The spin is about the pinch line (palm x as placed): 2.1 deg at seed 0 (1.2-4.3 at 0-3).
    assert r.twist_axis_error_deg < 5.0
    assert abs(r.final - r.target) <= 5.0 and r.held and r.ok, r.missed


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_pen_slides_along_its_axis_at_the_predicted_grip(seed):
    r = cp.run_controlled_pinch(object="pen", seed=seed)
    assert r.posture == "thumb-middle" and r.predicted_state == (3, 3)
    assert r.simulated_state == (3, 3) and not r.unwanted_slip
    # The band's top: half the load across the pinch line (pull 1 N + the pen's weight
    # 0.098 N, along palm -y with the wrist turned by eq. 3.7) passes mu F at the larger
    # contact force, F counting half the load along the line (as for the can): the closed
    # form of test_the_pens_slide_band_is_the_closed_form. Measured 2 mu F / L_t = 0.9994,
    # 0.9991, 0.9996, 1.0005 at seeds 0-3 (0.991-0.994 without the line load); bound 2e-3.
    F1, F2 = r.onset_forces_n
    L = r.pull_n + 0.01 * 9.81
    Lt = np.sqrt(L ** 2 - r.line_load_n ** 2)
    F = max(F1 - 0.5 * r.line_load_n, F2 + 0.5 * r.line_load_n)
    assert 2 * r.mu * F == pytest.approx(Lt, rel=2e-3)
    # Simulated onset (the speed past 10 mm/s for good) against the predicted, the task's
    # bound (ONSET_TOL_REL beyond the closed-form lag, 0.023 N here): measured 1.248/1.292,
    # 1.256/1.285, 1.277/1.299, 1.287/1.292 N at seeds 0-3.
    tol = cp.ONSET_TOL_REL * r.predicted_onset_n
    assert r.predicted_onset_n - r.onset_lag_n - tol <= r.onset_n <= r.predicted_onset_n + tol
    # Along its axis: the preferred translation (the load less its part along the pinch
    # line) against the pen's displacement, 5.5-5.8 deg at seeds 0-3 (the task allows 20).
    assert r.twist_axis_error_deg < 10.0
    # Caught again at 10 mm (10.5-10.7 mm measured), held to the end.
    assert abs(r.final - r.target) <= 0.005 and r.held and r.ok, r.missed


def _pinch_map_script():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "scripts" / "controlled_pinch_map.py"
    spec = importlib.util.spec_from_file_location("controlled_pinch_map", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("pull", [0.5, 2.0])
def test_the_pens_state_over_pull_is_the_predicted_one_either_side_of_its_boundaries(pull):
    # Two points of the map over grip and pull (scripts/controlled_pinch_map.py --object pen,
    # docs/controlled_pinch_pull_map.png; seed 0: 54 of 55 runs agree, 40 of 40 outside
    # +-10 % of a boundary): 5 % under the slide's onset (the simulated onset was 0.3-3.4 %
    # under the predicted at pull 1 N, seeds 0-3) the pen slides, [3, 3]; 5 % over the top
    # of the predicted states with a sliding contact it is held, [1, 1]. The map's own
    # classification (simulated_pen_state).
    mp = _pinch_map_script()
    first = cp.run_controlled_pinch(object="pen", pull=pull, seed=0, target=0.0,
                                    lower_s=mp.LOWER_S, duration=0.9 + mp.LOWER_S + mp.KEEP_S)
    ints = first.predicted_intervals
    held_from = ints[-1][0]
    assert ints[0][2] == 33 and ints[-1][2] == 11
    for g, want in ((0.95 * first.predicted_onset_n, (3, 3)), (1.05 * held_from, (1, 1))):
        r = cp.run_controlled_pinch(object="pen", pull=pull, slip_grip=g, target=0.0, seed=0,
                                    lower_s=mp.LOWER_S, duration=0.9 + mp.LOWER_S + mp.KEEP_S)
        assert mp.predicted_at(r.predicted_intervals, g) == want
        assert mp.simulated_pen_state(r) == want, (pull, g)


def test_the_cans_state_with_ideal_sensors_is_the_predicted_one_outside_the_band():
    # The can's map with noise-free sensors (scripts/controlled_pinch_map.py --sensors ideal,
    # docs/controlled_pinch_map_ideal.json: 36 of 40 agree, 20 of 20 outside +-10 %): the
    # check of the static analysis against Bullet's own friction, which is the analysis's
    # model (btMultiBodyConstraintSolver::solveSingleIteration clamps the two lateral rows
    # together to the cone mu N and the spinning row on its own to c N: no coupling).
    # Grips 10 % (the map's BAND) either side of the two predicted boundaries, the band
    # from the spin's detection: 10 % under the onset the excess moment 2 c dF turns the can
    # by 0.09 rad in the 0.5 s window (integrated), over ONSET_RATE_RAD_S's 0.05 rad; 5 % under it,
    # 0.04 rad, under (the ideal map's four misses are 0.4 % under the onset). With the
    # default sensors the slide's top is 7-20 % above the [2, 2] band's bottom at seeds 0-3
    # (a scan 4.1-4.8 N; the sensor noise shakes the thumb: test below).
    from dexhand.sim import SensorParams

    mp = _pinch_map_script()

    def run(g):
        return cp.run_controlled_pinch(object="soda_can", slip_grip=g, target=0.0, seed=0,
                                       lower_s=mp.LOWER_S, duration=0.9 + mp.LOWER_S + mp.KEEP_S,
                                       sensors=SensorParams.ideal())

    first = run(3.0)
    ints = first.predicted_intervals
    assert [s for _, _, s in ints] == [33, 22, 11], ints
    slide, onset = ints[0][1], ints[1][1]
    assert mp.simulated_state(first) == mp.predicted_at(ints, 3.0) == (3, 3)
    for g in (1.1 * slide, 0.9 * onset, 1.1 * onset):
        r = run(g)
        assert r.predicted_intervals == ints  # the same grasp at the hold, whatever the grip
        assert mp.simulated_state(r) == mp.predicted_at(ints, g), (g, ints)


@pytest.mark.xfail(strict=True, reason="the default sensors' joint-angle noise shakes the "
                   "thumb: the can slides 18 % above the predicted [2, 2] band's bottom")
def test_the_cans_state_with_default_sensors_at_4_5_n_seed_0_is_the_predicted_spin():
    # docs/controlled_pinch_map.json: 4.5 N spins at seeds 1-3 and slides at seed 0, the one
    # miss outside +-10 % of a boundary (22 of 23); at 4.0 N (4-6 % above the band's bottom)
    # it slides at every seed. At the hold the thumb's contact force (pybullet's) varies by
    # 13 % tangentially and 5 % along the normal (standard deviations, seed 0), 0.7 % and
    # 0.5 % with ideal sensors; the joint-angle noise alone drifts the thumb 0.6 mm at 4.5 N.
    mp = _pinch_map_script()
    r = cp.run_controlled_pinch(object="soda_can", slip_grip=4.5, target=0.0, seed=0,
                                lower_s=mp.LOWER_S, duration=0.9 + mp.LOWER_S + mp.KEEP_S)
    assert mp.predicted_at(r.predicted_intervals, 4.5) == (2, 2)
    assert mp.simulated_state(r) == (2, 2)


def test_wrist_onset_lag_is_the_integrated_spin():
    # Past the onset the net moment is M0 (cos th - cos th_on) ~ M0 sin(th_on) w t: integrate
    # I a = M0 sin(th_on) w t to the threshold, numerically, against the closed form.
    I, M0, th_on, w, th = 5.75e-4, 2.7e-3, np.radians(26.0), np.radians(40.0) / 1.5, 0.1
    dt, rate, t = 1e-6, 0.0, 0.0
    while rate < th:
        rate += M0 * np.sin(th_on) * w * t / I * dt
        t += dt
    assert cp.wrist_onset_lag_deg(th, I, M0, th_on, w) == pytest.approx(np.degrees(w * t), rel=1e-4)


def test_wrist_rate_bound_is_the_integrated_margin():
    # The kinetic energy I w^2 / 2 the margin of the twisting limits over the weight's moment
    # can give the can between the start and the onset, integrated numerically.
    I, M0, on, start = 5.75e-4, 2.7e-3, np.radians(27.0), np.radians(60.0)
    th = np.linspace(on, start, 200001)
    e = np.trapezoid(M0 * (np.cos(on) - np.cos(th)), th)
    assert cp.wrist_rate_bound(I, M0, on, start) == pytest.approx(np.sqrt(2 * e / I), rel=1e-6)
    # From 40 deg it is below the 0.47 rad/s of the former 40 deg / 1.5 s turn from rest.
    assert cp.wrist_rate_bound(I, M0, on, np.radians(40.0)) < np.radians(40.0) / 1.5


def test_wrist_turn_profile_ramps_then_holds_the_rate():
    th0, w, ramp = np.radians(60.0), np.radians(60.0) / 2.25, 0.5
    assert cp.wrist_turn_angle(-0.1, th0, w, ramp) == (th0, 0.0, 0.0)
    th, rate, acc = cp.wrist_turn_angle(0.25, th0, w, ramp)
    assert th == pytest.approx(th0 - 0.5 * (w / ramp) * 0.25 ** 2) and rate == pytest.approx(-w / 2)
    assert acc == pytest.approx(-w / ramp)
    th, rate, acc = cp.wrist_turn_angle(1.0, th0, w, ramp)
    assert th == pytest.approx(th0 - 0.5 * w * ramp - w * 0.5) and rate == -w and acc == 0.0
    assert cp.wrist_turn_angle(3.0, th0, w, ramp) == (0.0, 0.0, 0.0)


@pytest.mark.parametrize("seed", [0, 3])  # the nearest and the farthest onset of seeds 0-3
def test_the_can_spins_where_the_turning_wrist_makes_gravity_overcome_the_twisting_limit(seed):
    # The hand's base turned (Simulation(driven_wrist=True): a free base on a fixed
    # constraint that Bullet moves, the fingers and the can feel the turn) 60 deg about the
    # pinch line, the grip 4.8 N (held there: the weight's moment about the line is
    # M0 cos 60 deg), then turned back toward eq. 3.7's orientation (palm up), the rate ramped
    # up over 0.5 s to 26.7 deg/s (a can held about its pinch line by torsion alone follows a
    # turn from rest only as fast as the limits' margin allows, wrist_rate_bound); the
    # controller's gravity follows the wrist every tick (GraspController.set_gravity). The
    # moment grows as cos(theta) and passes 2 c F. The analysis on the grasp measured every
    # 10 ms, at that tick's gravity plus the turn's d'Alembert load, first predicts [2, 2]
    # at 28.9, 31.6, 31.1, 31.3 deg (seeds 0-3); the closed form from the grasp at the turn's
    # start, arccos(2 c F_max / M0), 29.0-30.4 deg. Simulated (the spin rate relative to the
    # palm past 0.1 rad/s for good): 29.5, 26.0, 29.1, 25.1 deg. (A rounding change in the
    # wrist's rotation matrix moved these by up to 3 deg: predicted 32.1, 32.1, 30.8, 32.4,
    # simulated 25.3, 28.6, 27.0, 25.8; the can creeps and wobbles, and the analysis runs on
    # the grasp as measured every 10 ms.)
    r = cp.run_wrist_turn(seed=seed)
    assert r.how == "pose" and np.isfinite(r.predicted_onset_deg)
    assert abs(r.closed_form_onset_deg - r.predicted_onset_deg) < 5.0
    # The bound is the task's (ONSET_TOL_REL) on the moment, cos(theta), beyond the
    # detection lag (closed form, wrist_onset_lag_deg: 11 deg here).
    ratio = np.cos(np.radians(r.onset_deg)) / np.cos(np.radians(r.predicted_onset_deg))
    hi = np.cos(np.radians(max(r.predicted_onset_deg - r.onset_lag_deg, 0.0))) / np.cos(
        np.radians(r.predicted_onset_deg))
    assert 1 - cp.ONSET_TOL_REL <= ratio <= hi + cp.ONSET_TOL_REL, (r.onset_deg, r.predicted_onset_deg)
    assert r.onset_ratio_bounds() == (ratio, 1 - cp.ONSET_TOL_REL, hi + cp.ONSET_TOL_REL)
    assert r.ok and not r.missed
    # In the predicted sense, with only the two fingertips touching; before the onset the
    # can creeps and wobbles about the line at up to 0.10-0.11 rad/s (as under gravity turned
    # in the palm frame, 0.11), where the teleported fixed base shook it at 0.28 rad/s.
    assert r.spin_sense_agrees and r.max_contacts == 1
    assert r.pre_onset_max_rate < 0.2
    # The wrist reached each tick's target within the constraint's lag (0.107 deg measured).
    assert 0 < r.max_wrist_lag_deg < 0.3


def test_cli_controlled_pinch(tmp_path, capsys):
    import json

    from dexhand import cli

    with pytest.raises(SystemExit) as e:
        cli.main(["run", "controlled-pinch", "--help"])
    assert e.value.code == 0
    assert "--posture" in capsys.readouterr().out
    assert cli.main(["run", "controlled-pinch", "--lower-s", "0"]) == 2
    assert "--lower-s must be a finite number > 0, got 0.0" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        cli.main(["run", "controlled-pinch", "--object", "block"])
    assert e.value.code == 2
    js = tmp_path / "pen.json"
    assert cli.main(["run", "controlled-pinch", "--object", "pen", "--plot", "", "--json",
                     str(js)]) == 0
    d = json.loads(js.read_text())
    assert d["posture"] == "thumb-middle" and d["predicted_state"] == 33 and not d["missed"]
    assert "target_distance_m" in d and np.isfinite(d["onset_N"])
    js = tmp_path / "can.json"
    rc = cli.main(["run", "controlled-pinch", "--plot", "", "--json", str(js)])
    d = json.loads(js.read_text())
    assert rc == (0 if not d["missed"] else 1)
    assert d["task"] == "controlled-pinch" and d["posture"] == "thumb-index"
    assert d["predicted_state"] == 22 and np.isfinite(d["onset_N"])


def test_cli_wrist_turn_checks_its_options(capsys):
    # The run itself is the wrist-turn test above (run_wrist_turn, the same call); here the
    # command's parse and checks, which refuse before any simulation.
    from dexhand import cli

    with pytest.raises(SystemExit) as e:
        cli.main(["run", "wrist-turn", "--help"])
    assert e.value.code == 0
    assert "--ramp-s" in capsys.readouterr().out
    assert cli.main(["run", "wrist-turn", "--turn-s", "0"]) == 2
    assert "--turn-s must be a finite number > 0, got 0.0" in capsys.readouterr().err
    assert cli.main(["run", "wrist-turn", "--grip", "9"]) == 2
    assert "grip must be in [0.3, 8.3] N, got 9.0" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        cli.main(["run", "wrist-turn", "--how", "teleport"])
    assert e.value.code == 2
