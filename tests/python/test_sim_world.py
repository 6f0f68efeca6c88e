"""dexhand.sim world: frames agree with HandModel, objects load with their file's
properties, an unactuated object falls, bad input gives clear errors."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

import dexhand
from dexhand.sim import Simulation, World
from dexhand.sim.world import quat_to_matrix, wxyz_to_xyzw


def test_fingertips_match_the_model_in_the_palm_frame_with_a_turned_wrist(hand, rng):
    # The palm frame placed anywhere in the world: pybullet's FK, taken back to the palm
    # frame, must equal HandModel.fingertip_pose (KDL), independent code on the same URDF.
    quat = rng.normal(size=4)
    quat /= np.linalg.norm(quat)
    with World(hand, wrist_position=(0.1, -0.2, 0.3), wrist_orientation=quat) as w:
        lower, upper = hand.joint_limits()
        for _ in range(3):
            q = lower + rng.random(16) * (upper - lower)
            w.set_joint_positions(q)
            tips = w.tip_positions_world()
            for i, f in enumerate(hand.fingers):
                np.testing.assert_allclose(w.to_palm(tips[i]), hand.fingertip_pose(f, q)[:3, 3],
                                           atol=1e-6)  # pybullet rounds its frames (~1e-8)
        np.testing.assert_allclose(w.gravity_in_palm(), quat_to_matrix(quat).T @ [0, 0, -9.81])


def test_object_loads_with_mass_inertia_and_friction_from_its_urdf(hand):
    # Expected values: urdf/objects/block.urdf (mass 0.1404 kg, lateral 0.6, spinning and
    # rolling 0.0001, izz 2.3985e-4); the same numbers ObjectModel reads.
    with World(hand) as w:
        b = w.add_object("block", (0.3, 0.0, 0.2))
        info = p.getDynamicsInfo(b, -1, physicsClientId=w.client)
        assert info[0] == pytest.approx(0.1404)
        assert info[2] == pytest.approx((5.265e-05, 0.00020826, 0.00023985), rel=1e-6)
        assert info[1] == pytest.approx(0.6)
        assert info[6] == pytest.approx(0.0001)  # rolling
        assert info[7] == pytest.approx(0.0001)  # spinning
        assert dexhand.ObjectModel.bundled("block").mass == pytest.approx(info[0])


def test_default_velocity_motors_are_off():
    # With every tendon at the same tension, R T = 0 (urdf/README.md: pretension is free);
    # with the motors off and no tendon friction, a straight finger palm-up then sags under
    # gravity alone. If pybullet's default velocity motors were on (they hold joints still
    # with a large force), nothing would move.
    from dexhand.sim import ActuatorParams
    with Simulation(None, actuators=ActuatorParams(friction_offset=0, friction_coefficient=0)) as sim:
        for _ in range(200):
            sim.step(np.ones(32))
        rec = sim.recording()
    assert rec.q_true[-1, 5] < -0.05  # index_mcp sags toward its -0.17 rad limit


def test_an_unactuated_object_falls_freely():
    # Block released 30 cm beyond the fingertips (no contact): z(t) = z0 - g t^2 / 2.
    # Bullet's semi-implicit Euler gives z0 - g dt^2 n(n+1)/2 after n steps, within dt g t.
    with Simulation("block", object_position=(0.35, 0.0, 0.2)) as sim:
        for _ in range(300):
            sim.step()
        rec = sim.recording()
    t = rec.t
    z = rec.object_position_true[:, 2]
    np.testing.assert_allclose(z, 0.2 - 0.5 * 9.81 * t ** 2, atol=9.81 * 1e-3 * t.max() + 1e-9)
    assert rec.contact_count.sum() == 0
    assert z[-1] < 0.2 - 0.4  # fell over 40 cm in 0.3 s: it is not held


def test_unknown_object_is_a_clear_error():
    with pytest.raises(ValueError, match="unknown object 'teapot'.*block"):
        Simulation("teapot")


def test_missing_object_file_is_a_clear_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="nothere.urdf"):
        Simulation(str(tmp_path / "nothere.urdf"))


def test_a_urdf_that_fails_to_load_is_a_clear_error(tmp_path, hand):
    bad = tmp_path / "broken.urdf"
    bad.write_text("<robot name='x'><link name='a'><inertial>")  # truncated XML
    with World(hand) as w:
        with pytest.raises(RuntimeError, match="could not load the object URDF .*broken.urdf"):
            w.add_object(bad, (0.3, 0, 0.2))
    with pytest.raises(RuntimeError, match="broken.urdf"):   # Simulation reads it first (ObjectModel)
        Simulation(str(bad))


def test_bad_wrist_pose_and_time_step_are_clear_errors(hand):
    with pytest.raises(ValueError, match="dt must be a positive"):
        World(hand, dt=0.0)
    with pytest.raises(ValueError, match="set_wrist_pose: bad pose"):
        World(hand, wrist_position=(np.nan, 0, 0))


def test_bad_object_pose_is_a_clear_error():
    with pytest.raises(ValueError, match="bad object pose"):
        Simulation("block", object_position=(0.3, np.nan, 0.1))
    with pytest.raises(ValueError, match="bad object pose"):
        Simulation("block", object_position=(0.3, 0, 0.1), object_quaternion=(0, 0, 0, 0))


def test_quaternion_conventions_round_trip():
    q = np.array([0.5, 0.5, 0.5, 0.5]) * np.array([1, -1, 1, 1])
    assert np.allclose(wxyz_to_xyzw(q), [-0.5, 0.5, 0.5, 0.5])


def test_an_object_rests_on_the_optional_table():
    # Block (unrotated: 3 cm tall along z, block.urdf) dropped 5 mm above a table top at
    # world z = -0.1 beside the hand: it comes to rest with its centre 15 mm above the top.
    with Simulation("block", grasp=False, object_position=(0.4, 0.0, -0.1 + 0.015 + 0.005),
                    table=-0.1) as sim:
        for _ in range(500):
            sim.step()
        rec = sim.recording()
    assert rec.object_position_true[-1, 2] == pytest.approx(-0.085, abs=5e-4)
    assert np.abs(rec.object_linear_velocity_true[-1]).max() < 1e-3


def test_object_state_is_in_the_palm_frame_when_the_wrist_turns():
    # Wrist turned 90 degrees about world x: world gravity (0, 0, -9.81) is (0, -9.81, 0)
    # in the palm frame, and a free object's palm-frame velocity follows it: v = g_palm t.
    s = np.sqrt(0.5)
    with Simulation("block", object_position=(0.4, 0.0, 0.0), wrist_quaternion=(s, s, 0, 0)) as sim:
        np.testing.assert_allclose(sim.gravity_palm, [0, -9.81, 0], atol=1e-12)
        for _ in range(100):
            sim.step()
        rec = sim.recording()
        np.testing.assert_allclose(rec.object_linear_velocity_true[-1], [0, -9.81 * 0.099, 0],
                                   atol=1e-6)
        np.testing.assert_allclose(rec.object_position_true[0], [0.4, 0.0, 0.0], atol=1e-12)
        # Moving the wrist later moves gravity in the palm frame with it.
        sim.set_wrist_pose((0, 0, 0), (1, 0, 0, 0))
        np.testing.assert_allclose(sim.gravity_palm, [0, 0, -9.81])


def test_substeps_split_the_period():
    # 4 substeps of 0.25 ms: the semi-implicit Euler error of free fall shrinks with the
    # physics step (g h t / 2, h = dt / substeps), so it is within g (dt / 4) t of exact.
    with Simulation("block", object_position=(0.35, 0.0, 0.2), substeps=4) as sim:
        for _ in range(200):
            sim.step()
        rec = sim.recording()
    exact = 0.2 - 0.5 * 9.81 * rec.t ** 2
    err = np.abs(rec.object_position_true[:, 2] - exact)
    assert err.max() <= 9.81 * 0.25e-3 * rec.t.max() + 1e-9
    assert err.max() > 0  # and it is a real integration, not the formula
    with pytest.raises(ValueError, match="substeps must be an integer >= 1"):
        Simulation(None, substeps=0)


def test_gui_without_a_display_falls_back_to_direct(hand, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with World(hand, gui=True) as w:
        assert not w.gui
        assert p.getConnectionInfo(w.client)["connectionMethod"] == p.DIRECT
    assert "no display" in capsys.readouterr().out


def test_the_optional_wall_has_its_face_where_asked(hand):
    with World(hand) as w:
        wall = w.add_wall(0.3)
        lo, hi = p.getAABB(wall, physicsClientId=w.client)
    assert lo[0] == pytest.approx(0.3, abs=2e-3) and hi[0] == pytest.approx(0.34, abs=2e-3)


def test_gravity_can_be_turned_in_the_palm_frame():
    # Turning gravity to palm +x (as if the hand pointed its fingers down): a free object
    # accelerates along palm +x at 9.81 m/s^2.
    with Simulation("block", object_position=(0.4, 0.0, 0.1)) as sim:
        sim.set_gravity_in_palm((9.81, 0.0, 0.0))
        np.testing.assert_allclose(sim.gravity_palm, [9.81, 0, 0])
        for _ in range(101):
            sim.step()
        rec = sim.recording()
    np.testing.assert_allclose(rec.object_linear_velocity_true[-1], [9.81 * 0.1, 0, 0], atol=1e-6)
    with World(dexhand.utah_mit_hand()) as w, pytest.raises(ValueError, match="gravity must be finite"):
        w.set_gravity((np.nan, 0, 0))


@pytest.mark.parametrize("rolling", [0.0, 0.002])
def test_rolling_friction_in_an_object_urdf_is_honoured(hand, tmp_path, rolling):
    # A 25 mm ball rolling without slip on the table decelerates by a = 5 r g / (7 R) (the
    # resistance moment r N on a solid sphere, I = 2/5 m R^2), with Bullet's combined
    # r = r_ball mu_table + r_table mu_ball = 0.5 r_ball (urdf/README.md). r = 0.002 m:
    # 0.28 m/s^2; without rolling friction it keeps its speed.
    text = dexhand.data_path("objects", "sphere.urdf").read_text()
    ball = tmp_path / "ball.urdf"
    ball.write_text(text.replace('<rolling_friction value="0.0001"/>', f'<rolling_friction value="{rolling}"/>'))
    assert str(rolling) in ball.read_text()
    R, v0, T = 0.025, 0.5, 0.5
    with World(hand) as w:
        w.add_table(-0.5)
        start = (0.2, -0.3, -0.5 + R)   # on the 1 m table, far below the hand, rolling along +y
        b = w.add_object(ball, start)
        w.reset_body(b, start, (0, 0, 0, 1), (0.0, v0, 0.0), (-v0 / R, 0.0, 0.0))
        for _ in range(100):   # settle the contact
            w.step()
        v_start, _ = w.body_velocity(b)
        for _ in range(int(T / w.dt)):
            w.step()
        v_end, om = w.body_velocity(b)
    a = (v_start[1] - v_end[1]) / T
    expected = 5.0 * (0.5 * rolling) * 9.81 / (7.0 * R)
    assert a == pytest.approx(expected, rel=0.1, abs=0.01)
    assert -om[0] * R == pytest.approx(v_end[1], rel=0.02)  # still rolling, not sliding


def test_the_contact_truth_per_link_sums_to_the_finger_groups():
    # Expected: every hand-object point lands on one link row (the base on row 0); the
    # rows of a finger's links sum to that finger's group (the same points, another
    # grouping), and on a fingertip grasp only the three distal links carry contacts.
    sim = Simulation("block", seed=0)
    try:
        from dexhand.sim import GripController

        ctrl = GripController(sim.hand, sim.placement, grip=3.0, object_mass=sim.object_mass,
                              gravity_palm=sim.gravity_palm)
        rec = sim.run(ctrl, 0.2)
        groups = np.asarray(sim.world.contact_group_of_link)
        lf, ln, lc = rec.contact_link_force_true, rec.contact_link_normal_force_true, rec.contact_link_count
        assert lf.shape == (200, len(groups) + 1, 3) and lc.dtype == np.int64
        group_of_row = np.r_[4, groups]
        for g in range(5):
            rows = group_of_row == g
            np.testing.assert_allclose(lf[:, rows].sum(axis=1), rec.contact_force_true[:, g], atol=1e-12)
            np.testing.assert_allclose(ln[:, rows].sum(axis=1), rec.contact_normal_force_true[:, g], atol=1e-12)
            np.testing.assert_array_equal(lc[:, rows].sum(axis=1), rec.contact_count[:, g])
        touching = set(np.flatnonzero(lc[-1]) - 1)
        assert touching == set(sim.world.tip_links[:3])  # thumb, index, middle distal links
        assert sim.truth()["contact_link_force"].shape == (len(groups) + 1, 3)
    finally:
        sim.close()


def test_the_link_summary_of_any_two_bodies_is_pybullets_points_merged(tmp_path):
    # Issue 17: the simulator's per-link summary (summarise_link_contacts, C++) for the hand
    # against two balls at once and for the two balls against each other (an object-object
    # contact), against the same merge done here in numpy on pybullet's raw points (the
    # expected values: sums of its forces, its normal-force weighted points and normals).
    import pybullet as p

    from dexhand.tasks.link_contacts import body_contacts, link_names

    ball = tmp_path / "ball.urdf"
    ball.write_text("""<?xml version="1.0"?><robot name="b"><link name="b">
      <inertial><mass value="0.05"/><inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0"
      izz="2e-5"/></inertial><collision><geometry><sphere radius="0.02"/></geometry>
      </collision></link></robot>""")
    hand = dexhand.utah_mit_hand()
    with World(hand) as w:
        # Two balls on the palm face (z = 15 mm), side by side, the second pushed into the first.
        a = w.add_object(ball, (0.06, -0.01, 0.036))
        b = w.add_object(ball, (0.06, 0.031, 0.036))
        for _ in range(50):
            p.applyExternalForce(b, -1, (0, -1.0, 0), (0, 0, 0), p.LINK_FRAME, physicsClientId=w.client)
            w.step()
        names = link_names(w)
        for body_a, body_b in ((w.hand_id, a), (w.hand_id, b), (a, b)):
            got = body_contacts(w, body_a, body_b, names if body_a == w.hand_id else None)
            raw = [cp for cp in p.getContactPoints(body_a, body_b, physicsClientId=w.client)
                   if cp[8] <= 1e-4]
            links = sorted({cp[3] for cp in raw})
            assert [c.link_index for c in got] == links and links, (body_a, body_b)
            R = w.wrist_rotation.T
            for c in got:
                pts = [cp for cp in raw if cp[3] == c.link_index]
                fn = np.array([cp[9] for cp in pts])
                f = -sum(cp[9] * np.array(cp[7]) + cp[10] * np.array(cp[11]) + cp[12] * np.array(cp[13])
                         for cp in pts)
                wgt = fn / fn.sum() if fn.sum() > 0 else np.full(len(pts), 1 / len(pts))
                n = -(wgt[:, None] * np.array([cp[7] for cp in pts])).sum(axis=0)
                np.testing.assert_allclose(c.force, R @ f, atol=1e-12)
                np.testing.assert_allclose(c.point, w.to_palm((wgt[:, None] * np.array([cp[5] for cp in pts])).sum(axis=0)), atol=1e-12)
                np.testing.assert_allclose(c.normal, R @ (n / np.linalg.norm(n)), atol=1e-12)
                assert c.num_points == len(pts) and c.normal_force == pytest.approx(fn.sum(), abs=1e-12)
        ab = body_contacts(w, a, b)
        assert [c.link for c in ab] == ["base"] and ab[0].normal_force > 0.5  # pushed with 1 N
        assert ab[0].normal[1] > 0.99  # into b, along +y


def _face_seen_by_a_sphere(world, body, side, gap=5e-4, radius=0.011):
    """(distance, point z in the box frame, normal) pybullet reports between ``body`` (a
    box at the origin, unturned) and a sphere `gap` off its face on ``side`` (+1/-1 in z)."""
    c = world.client
    half = 0.5 * min(p.getCollisionShapeData(body, -1, physicsClientId=c)[0][3])
    pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
    shape = p.createCollisionShape(p.GEOM_SPHERE, radius=radius, physicsClientId=c)
    s = p.createMultiBody(0.0, shape, -1, [pos[0] + 0.003, pos[1] + 0.002,
                                           pos[2] + side * (half + radius + gap)],
                          physicsClientId=c)
    cp = p.getClosestPoints(body, s, 0.01, physicsClientId=c)
    p.removeBody(s, physicsClientId=c)
    assert len(cp) == 1
    return cp[0][8], cp[0][5][2] - pos[2], np.asarray(cp[0][7]), half


@pytest.mark.parametrize("name", ["card", "block"])
def test_a_thin_box_has_both_faces_where_its_urdf_puts_them(hand, name):
    # Issue 14, the card: pybullet's URDF importer gives every shape a 1 mm margin and
    # btBoxShape shrinks its core by it, so a box under 2 mm thick (the card: 0.76 mm) had
    # a negative core; a sphere on one face then saw it 0.62 mm outside the box with a
    # skewed normal (before World.add_object's thin_box_margin: distance -0.05 mm instead
    # of 0.5, point at -0.93 mm instead of -0.38, normal off by 0.024). Expected: the
    # URDF's geometry, closed form (the face at +-half, the distance the gap, the normal
    # the face's), on both faces, from pybullet's own getClosestPoints.
    from dexhand.sim.world import SAFE_MARGIN_SHARE

    with World(hand) as w:
        body = w.add_object(name, [0.2, 0.0, 0.3])
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=w.client)
        # lay the object's thinnest axis along world z, at a known place
        half_extents = np.asarray(p.getCollisionShapeData(body, -1, physicsClientId=w.client)[0][3]) / 2
        thin = int(np.argmin(half_extents))
        rot = {0: [0.0, np.sqrt(0.5), 0.0, np.sqrt(0.5)], 1: [np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5)],
               2: [0.0, 0.0, 0.0, 1.0]}[thin]
        w.reset_body(body, [1.0, 1.0, 1.0], rot)
        margin = p.getDynamicsInfo(body, -1, physicsClientId=w.client)[11]
        for side in (+1, -1):
            dist, z, n, half = _face_seen_by_a_sphere(w, body, side)
            assert dist == pytest.approx(5e-4, abs=1e-6), (name, side)
            assert z == pytest.approx(side * half, abs=1e-6), (name, side)
            np.testing.assert_allclose(n, [0.0, 0.0, -side], atol=1e-6)
    if name == "card":
        assert margin == pytest.approx(SAFE_MARGIN_SHARE * 0.00038, rel=1e-6)
    else:
        assert margin == pytest.approx(0.001)  # pybullet's own, unchanged for a thick box
