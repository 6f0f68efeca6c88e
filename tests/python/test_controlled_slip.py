"""The controlled-slip task (issue 16): the analysis of dexhand.slip chooses the grip, the
simulated hand (real pybullet, the real controller) shows the predicted constraint state.

Where the expected values come from: the closed form of Coulomb friction shared in
proportion to the normal forces (held iff mu * sum F >= the load; the sharing is what the
simulator does, measured in controlled_slip.py's doc); the hand derivation of the finite
motions of a block between two flat faces (seed 000 eq. 2.42); pybullet's own dynamics for
what happens.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dexhand import slip
from dexhand.slip.examples import block_example
from dexhand.tasks import controlled_slip as cs

from conftest import lcm_test_url

DEXHAND = str(Path(sys.executable).with_name("dexhand"))


def synthetic_grasp(f_thumb=6.0, f_fingers=6.0, mu=0.6, grip=4.0) -> cs.MeasuredGrasp:
    """Contacts exactly on the X axis, faces normal to X, 15 mm from the centre of mass."""
    return cs.MeasuredGrasp(points=np.array([[-0.015, 0, 0], [0.015, 0, 0]]),
                            normals=np.array([[-1.0, 0, 0], [1.0, 0, 0]]),
                            normal_forces=np.array([f_thumb, f_fingers]), grip=grip, mu=mu,
                            weight=np.array([0, 0, -1.377324]))


def test_finite_motion_narrows_the_two_sliding_faces_to_the_slide():
    # Seed 000 sec. 7.2's block with both contacts sliding ([3, 3]) under gravity: eq. 3.2
    # leaves the slide along the faces and the rotation about the contact line. A finite
    # rotation makes both fingertips penetrate the flat faces (second order: b (1 - cos)),
    # a translation along the faces keeps them on it: one twist is left, -y (the weight).
    ex = block_example()
    state = [slip.contact_type(3)] * 2
    w = ex.gravity(0.0)
    motion = slip.slip_motion(slip.grasp_permissible_twists(ex.grasp, state), w)
    assert motion.outcome == slip.SlipOutcome.MULTIPLE_TWISTS
    t = slip.narrow_by_finite_motion(ex.grasp, state, motion)
    assert t is not None
    np.testing.assert_allclose(t, [0, -1, 0, 0, 0, 0], atol=1e-12)



def test_the_finite_motion_tolerance_is_for_rounding_only():
    # The same faces tilted by 1.5 deg (as the block sits in the simulated hand): the slide
    # along them has a clearance of +-1e-16 m (rounding), which tol = 0 reads as blocked.
    a = np.radians(1.5)
    n = np.array([np.cos(a), np.sin(a), 0.0])
    k = np.array([1000.0, 1000.0, 2000.0, 0, 0, 0.05])
    g = slip.SlipGrasp([slip.make_slip_contact(-0.015 * n, -n, k, 0.6, 0.0),
                        slip.make_slip_contact(0.015 * n, n, k, 0.6, 0.0)], planar=True)
    state = [slip.contact_type(3)] * 2
    w = np.array([0, -1.0, 0, 0, 0, 0])
    motion = slip.slip_motion(slip.grasp_permissible_twists(g, state), w)
    t = slip.narrow_by_finite_motion(g, state, motion, tol=cs.FINITE_TOL_M)
    np.testing.assert_allclose(t, [np.sin(a), -np.cos(a), 0, 0, 0, 0], atol=1e-12)  # along the faces
    assert slip.narrow_by_finite_motion(g, state, motion, tol=0.0) is None
    clear = [slip.finite_clearance(c.surface, c.frame, t, g.finite_step) for c in g.contacts]
    assert max(abs(c) for c in clear) < 1e-15
    # A rotation about the contact line: 15 mm (1 - cos 1 mrad) = 7.5e-9 m into each face.
    rot = np.array([0, 0, 0, 0, 0, 1.0])
    assert [slip.finite_clearance(c.surface, c.frame, rot, g.finite_step)
            for c in g.contacts] == pytest.approx([-7.5e-9] * 2, rel=1e-3)


@pytest.mark.parametrize("f_thumb, f_fingers", [(6.0, 6.0), (6.0, 5.8)])
def test_grip_band_is_the_closed_form(f_thumb, f_fingers):
    # Eq. 5.9 for two contacts on one line through the centre of mass, a load along their
    # faces: moment balance gives each half the load, whatever the springs; the grasp
    # force adds F_i at contact i. So contact i slides below g_i = g0 (load / 2) / (mu F_i0)
    # (Coulomb; the simulator shares the same way, controlled_slip.py's doc). Unequal F:
    # the smaller slides first, and between the two g_i the state is [2, 3] or [3, 2].
    m = synthetic_grasp(f_thumb=f_thumb, f_fingers=f_fingers)
    S = m.normal_forces.sum()
    for pull in (0.0, 1.0, 2.5):
        load = 1.377324 + pull
        g = [m.grip * (load / 2) / (m.mu * F) for F in m.normal_forces]
        held = cs.grip_band(m, (0, 0, -pull), (2, 2), 0.3, 10.0)
        slide = cs.grip_band(m, (0, 0, -pull), (3, 3), 0.3, 10.0)
        assert len(held) == 1 and held[0][0] == pytest.approx(max(g), rel=1e-9)
        assert len(slide) == 1 and slide[0] == pytest.approx((0.3, min(g)), rel=1e-9)
        if f_thumb == f_fingers:
            assert max(g) == pytest.approx(load / (m.mu * S / m.grip), rel=1e-12)
        else:
            # the fingers' smaller force slides first: thumb sticks, fingers slide
            assert cs.grip_band(m, (0, 0, -pull), (3, 2), 0.3, 10.0) == []
            assert cs.grip_band(m, (0, 0, -pull), (2, 3), 0.3, 10.0)[0] == \
                pytest.approx((min(g), max(g)), rel=1e-9)
        assert cs.predict(m, 1.1 * max(g), (0, 0, -pull)).state == (2, 2)
        below = cs.predict(m, 0.9 * min(g), (0, 0, -pull))
        assert below.state == (3, 3) and below.narrowed
        np.testing.assert_allclose(below.twist, [0, -1, 0, 0, 0, 0], atol=1e-9)  # palm -z


def test_a_finger_lifts_when_the_load_pulls_it_off():
    # A load along palm +x pushes the block onto the fingers and off the thumb: with equal
    # normal springs (eq. 5.9) the thumb's normal force drops by half the load, so 1.5 N
    # at each side and a 4 N push leave the thumb 1.5 - 2 < 0: no contact (type 4).
    m = synthetic_grasp(f_thumb=1.5, f_fingers=1.5, grip=1.0)
    p = cs.predict(m, 1.0, (4.0, 0, 0))
    assert p.state[0] == 4


def test_the_block_slides_the_chosen_way_and_is_held_again():
    r = cs.run_controlled_slip(desired="slide", seed=0)
    assert r.ok, r.missed
    assert r.grip_chosen and r.predicted_band_n and r.predicted_band_n[0][0] <= r.slip_grip_n
    assert r.slip_grip_n < r.predicted_band_n[0][1]
    assert r.predicted_state == r.simulated_state == (3, 3)
    assert r.twist_axis_error_deg < 20.0
    # Eq. 3.7 on the desired slide (palm -z): the palm up, theta = phi = 0; the predicted
    # slide is along the faces, tilted about 1.5 deg in the hand, so gravity does cos(tilt)
    # of its most work on it (eq. 3.6: -m g v_z against m g |v|).
    assert r.gravity_theta_deg == pytest.approx(0.0, abs=1e-9)
    assert r.gravity_phi_deg == pytest.approx(0.0, abs=1e-9)
    v = np.asarray(r.predicted_twist[:3])
    assert r.gravity_work_share == pytest.approx(-v[2] / np.linalg.norm(v), rel=1e-9)
    assert r.gravity_work_share > math.cos(math.radians(5.0))
    assert abs(r.final_distance_m - 0.01) < 0.005 and r.held
    # The onset of the slide while the grip is lowered (the object past 10 mm/s): within
    # 3 % of the prediction, the band in which the fixed-grip runs found the simulated
    # boundary (1.4-2.7 % above the predicted, README).
    assert r.onset_n == pytest.approx(r.predicted_onset_n, rel=0.03)


def test_the_held_case_and_a_miss():
    r = cs.run_controlled_slip(desired="hold", seed=0)
    assert r.ok, r.missed
    assert r.predicted_state == r.simulated_state == (2, 2)
    assert max(r.drift_mm) < 1e3 * cs.SLIDE_DRIFT_M
    # A grip given in the held region while a slide is desired: the prediction is met
    # ([2, 2] happens) but the desired slip is not, and the task says so.
    r = cs.run_controlled_slip(desired="slide", slip_grip=3.0, seed=0)
    assert r.predicted_state == r.simulated_state == (2, 2)
    assert not r.ok and any(m.startswith("desired slip") for m in r.missed)


@pytest.mark.parametrize("pull, factor", [(0.5, 0.6), (0.5, 1.5), (2.0, 0.6), (2.0, 1.5)])
def test_map_and_simulation_agree_away_from_the_boundary(pull, factor):
    # 30 % or more from the predicted boundary grip (the full sweep,
    # scripts/controlled_slip_map.py, found its one disagreement of 48 at 1 % from it).
    m = cs.measure_under_load(pull=pull)
    boundary = cs.grip_band(m, (0, 0, -pull), (2, 2), 0.3, 4.0)[0][0]
    r = cs.run_controlled_slip(pull=pull, slip_grip=factor * boundary)
    assert r.simulated_state == r.predicted_state == ((3, 3) if factor < 1 else (2, 2))


def test_cli_json_exit_codes_and_registry(tmp_path):
    from dexhand.tasks import get_task
    from dexhand.tasks.registry import without_timing

    js = tmp_path / "cs.json"
    ok = subprocess.run([DEXHAND, "run", "controlled-slip", "--plot", "", "--json", str(js)],
                        capture_output=True, text=True, timeout=600)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    d = json.loads(js.read_text())
    for k in ("predicted_onset_N", "onset_N", "twist_axis_error_deg", "unwanted_slip",
              "predicted_state", "simulated_state", "predicted_band_n"):
        assert k in d, k
    assert d["state_agrees"] and d["predicted_state"] == 33 and not d["unwanted_slip"]
    # flat values only: a sweep row must fit a CSV
    assert all(v is None or isinstance(v, (bool, int, float, str)) for v in d.values())
    spec = get_task("controlled-slip")
    row = spec.summary(**spec.defaults())
    assert without_timing(row) == without_timing(d)  # the sweep's row is the run's JSON
    missed = subprocess.run([DEXHAND, "run", "controlled-slip", "--slip-grip", "3",
                             "--plot", ""], capture_output=True, text=True, timeout=600)
    assert missed.returncode == 1 and "MISSED: desired slip" in missed.stdout
    bad = subprocess.run([DEXHAND, "run", "controlled-slip", "--hold-grip", "nan"],
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "hold_grip" in bad.stderr
    h = subprocess.run([DEXHAND, "run", "controlled-slip", "--help"], capture_output=True,
                       text=True, timeout=60)
    assert h.returncode == 0 and "--slip-grip" in h.stdout


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="only the block"):
        cs.run_controlled_slip(object="pen")
    with pytest.raises(ValueError, match="desired"):
        cs.run_controlled_slip(desired="spin")
    with pytest.raises(ValueError, match="slip_grip"):
        cs.run_controlled_slip(slip_grip=0.1)
    with pytest.raises(ValueError, match="lower_start"):
        cs.run_controlled_slip(lower_start=0.2)
    assert math.isfinite(cs.SLIDE_DRIFT_M)


def test_the_predicted_state_goes_out_on_lcm():
    # In-process memq:// (the subscriber and the task share the LCM instance).
    import lcm

    from dexhand_lcm import constraint_state_t

    lc = lcm.LCM("memq://")
    got = []
    lc.subscribe(cs.CHANNEL, lambda ch, data: got.append(constraint_state_t.decode(data)))
    r = cs.run_controlled_slip(lcm=lc)
    while lc.handle_timeout(0) > 0:
        pass
    assert r.ok, r.missed
    # From HOLD on, every PUBLISH_TICKS ticks: t_hold = 28 ms, 2 s run.
    assert len(got) == math.ceil((2.0 - r.t_hold - 1e-9) / (cs.PUBLISH_TICKS * 1e-3))
    assert all(g.desired_code == 33 and g.num_contacts == 2 for g in got)
    assert got[0].band_hi == pytest.approx(r.predicted_band_n[0][1])
    t = [g.utime * 1e-6 for g in got]
    # Held under the load before the lowering: predicted and observed [2, 2].
    before = [g for g, ti in zip(got, t) if r.t_hold + 0.4 < ti < r.t_lower]
    assert before and all(g.predicted_code == 22 == g.observed_code for g in before)
    # In the band during the slide: [3, 3], narrowed to the slide along palm -z.
    sliding = [g for g, ti in zip(got, t) if g.grip < g.band_hi and ti < r.t_raise]
    assert sliding and all(g.predicted_code == 33 and g.narrowed for g in sliding)
    assert np.asarray(sliding[-1].twist) @ [0, 0, -1, 0, 0, 0] > 0.99
    # After the raise: it did slide since the lowering.
    assert got[-1].observed_code == 33 and got[-1].predicted_code == 22


def test_cli_publishes_on_udpm_and_refuses_a_url_without_ttl():
    import os
    import threading

    import lcm

    from dexhand_lcm import constraint_state_t

    url = lcm_test_url()
    lc = lcm.LCM(url)
    got = []
    lc.subscribe(cs.CHANNEL, lambda ch, data: got.append(constraint_state_t.decode(data)))
    stop = threading.Event()

    def listen():
        while not stop.is_set():
            lc.handle_timeout(50)

    th = threading.Thread(target=listen)
    th.start()
    try:
        r = subprocess.run([DEXHAND, "run", "controlled-slip", "--desired", "hold", "--lcm", url,
                            "--plot", ""], capture_output=True, text=True, timeout=600)
    finally:
        import time

        time.sleep(0.3)
        stop.set()
        th.join(5)
    assert r.returncode == 0, r.stdout + r.stderr
    assert len(got) >= 150  # 198 sent on loopback; a few may be dropped under load
    assert all(g.desired_code == 22 for g in got)
    bad = subprocess.run([DEXHAND, "run", "controlled-slip", "--lcm",
                          "udpm://239.255.76.67:7667", "--plot", ""], capture_output=True,
                         text=True, timeout=60)
    assert bad.returncode == 2 and "ttl=0" in bad.stderr
