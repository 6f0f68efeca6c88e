"""Rotation about a chosen contact (issue 16, controlled_pivot.py): the can pinched across
its diameter pivots about the fingertip that sticks while the other slides.

Where the expected values come from:
- the band, by hand (module doc of controlled_pivot): the two contacts carry L/2 each by
  moment balance about the centre of mass on the pinch line, and F = (m_g +- |N|)/2 by
  statics along it; the heavier contact sticks while L/2 < mu (m_g + |N|)/2, the lighter
  slides while L/2 >= mu (m_g - |N|)/2: L/mu - |N| < m_g <= L/mu + |N|. The analysis
  (grasp_force_range: eq. 4.6-4.14, 5.9, 6.2) must give it to rounding;
- the twist, by hand: in [2, 3] the permissible twists are the rotations about the sticking
  contact (eq. 2.48), and eq. 3.1 keeps the sense in which the load does positive work:
  a rotation about the plane's normal with its centre at that contact;
- the finite check (eq. 2.42), by hand: a slab rotated about a point of one face penetrates
  a point on the other face by 2 b (1 - cos a) (so a block cannot pivot between rigid
  fingers), while the can's circle turned about a point of its rim clears the opposite point
  (|2 R x - R n'| > R);
- eq. 3.6 by hand: gravity tilted by phi does cos(phi) of its most work on the pivot;
- on the hand, pybullet's own dynamics: the measured motion against the prediction made from
  the grasp measured at the lowering.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dexhand.tasks import controlled_pivot as cv

R = 0.033           # the can's radius (m)
W = 0.38 * 9.81     # its weight (N)
MU = 0.5


def synthetic(phi_deg: float, grip: float = 5.0, radius: float = R) -> cv.PivotGrasp:
    """The pinch by hand: contacts at -+R on the analysis X (palm x), the thumb first, gravity
    tilted by phi (eq. 3.5: palm (-sin phi, 0, -cos phi) W), the forces a squeeze of 2 grip
    plus the line load's statics (the thumb g + N, the index g)."""
    phi = math.radians(phi_deg)
    f_palm = W * np.array([-math.sin(phi), 0.0, -math.cos(phi)])
    f = cv.PALM_TO_REF @ f_palm
    N = W * math.sin(phi)   # toward the thumb
    return cv.PivotGrasp(np.array([[-radius, 0, 0], [radius, 0, 0]]),
                         np.array([[-1.0, 0, 0], [1.0, 0, 0]]), np.array([grip + N, grip]),
                         grip, MU, 2.5e-4, radius, np.concatenate([f, np.zeros(3)]))


@pytest.mark.parametrize("phi_deg, pivot", [(20.0, "thumb"), (-20.0, "index"), (35.0, "thumb")])
def test_the_pivot_band_is_the_closed_form(phi_deg, pivot):
    m = synthetic(phi_deg)
    L, N = W * math.cos(math.radians(phi_deg)), abs(W * math.sin(math.radians(phi_deg)))
    band = cv.pivot_band(m, cv.PIVOTS[pivot][2], 0.3, 12.0)
    assert len(band) == 1
    lo, hi = band[0]
    assert m.magnitude(lo) == pytest.approx(L / MU - N, abs=1e-6)
    assert m.magnitude(hi) == pytest.approx(L / MU + N, abs=1e-6)
    # In the commanded grip (the index is the MOVER, g; the thumb carries g + N).
    assert (lo, hi) == pytest.approx(cv.closed_form_band(L, m.line_load, MU, pivot), abs=1e-6)
    assert (lo, hi) == pytest.approx(cv.closed_form_band_measured(m), abs=1e-6)


@pytest.mark.parametrize("phi_deg, pivot", [(20.0, "thumb"), (-20.0, "index")])
def test_in_the_band_the_one_twist_is_the_rotation_about_the_sticking_contact(phi_deg, pivot):
    m = synthetic(phi_deg)
    (lo, hi), = cv.pivot_band(m, cv.PIVOTS[pivot][2], 0.3, 12.0)
    pr = cv.predict_pivot(m, 0.5 * (lo + hi))
    assert pr.state == cv.PIVOTS[pivot][2] and pr.outcome == "unique"
    # A rotation about palm y, its centre (palm, from the centre of mass) at the contact.
    k = 0 if pivot == "thumb" else 1
    contact = cv.PALM_TO_REF.T @ m.points[k]
    np.testing.assert_allclose(pr.centre[[0, 2]], contact[[0, 2]], atol=1e-9)
    assert abs(pr.twist[4]) == pytest.approx(1.0 / math.hypot(1.0, R), rel=1e-9)
    # The sense gravity drives: the centre of mass moves along the load's tangential part.
    v = pr.twist[:3]
    assert v @ (cv.PALM_TO_REF.T @ m.load[:3]) > 0
    # In 3D the same state leaves also the turn about palm z through the pivot (the sliding
    # contact moving along the can's axis), which the load does no work on.
    assert pr.outcome_3d == "multiple"
    # Eq. 3.6: cos(phi) of gravity's most work.
    from dexhand import slip

    ga = slip.gravity_strategy_angles(pr.twist)
    share = slip.gravity_work(0.0, math.radians(phi_deg), 1.0, pr.twist, 1.0) / ga.max_work_per_weight
    assert share == pytest.approx(math.cos(math.radians(phi_deg)), abs=1e-9)


def test_outside_the_band_the_can_is_held_or_slides_with_both():
    m = synthetic(20.0)
    (lo, hi), = cv.pivot_band(m, (2, 3), 0.3, 12.0)
    assert cv.predict_pivot(m, hi + 0.05).state == (2, 2)
    assert cv.predict_pivot(m, hi + 0.05).outcome == "held"
    assert cv.predict_pivot(m, lo - 0.05).state == (3, 3)


def test_palm_up_leaves_no_pivot_band():
    # Eq. 3.7 alone (gravity along the pivot's centre-of-mass motion, phi = 0): both contacts
    # carry the same force, so both slide at one grip, W / (2 mu), and no grip pivots.
    m = synthetic(0.0)
    assert cv.pivot_band(m, (2, 3), 0.3, 12.0) == []
    assert cv.pivot_band(m, (3, 2), 0.3, 12.0) == []


def test_a_slab_cannot_pivot_between_rigid_points_but_the_can_can():
    from dexhand import slip

    # Eq. 2.42 by hand: turning a slab 2 b thick about a point of one face by a moves the
    # other face 2 b (1 - cos a) into the opposite finger's point; the can's circle clears it.
    m = synthetic(20.0)
    (lo, hi), = cv.pivot_band(m, (2, 3), 0.3, 12.0)
    g = cv.pivot_slip_grasp(m)
    flat = slip.SlipGrasp([slip.make_slip_contact(p, n, np.array([1e3, 1e3, 2e3, 0, 0, 0.05]), MU)
                           for p, n in zip(m.points, m.normals)], planar=True)
    types = [slip.contact_type(2), slip.contact_type(3)]
    on_slab = slip.state_motion(flat, types, m.load)
    on_can = slip.state_motion(g, types, m.load)
    assert on_slab.finite_blocked and on_slab.outcome.value == 0
    assert not on_can.finite_blocked and on_can.outcome.value == 1


# --- On the hand ---------------------------------------------------------------------

_RUNS: dict = {}


def run(pivot: str, seed: int) -> cv.PivotResult:
    if (pivot, seed) not in _RUNS:
        _RUNS[(pivot, seed)] = cv.run_controlled_pivot(pivot=pivot, seed=seed)
    return _RUNS[(pivot, seed)]


def _the_pivot_is_the_predicted_one(r: cv.PivotResult) -> None:
    want = cv.PIVOTS[r.pivot][2]
    # The analysis, on the grasp measured at the lowering, agrees with the closed form on
    # the same measured forces (the centre of mass lies 0.1-0.3 mm off the pinch line).
    (lo, hi), = r.predicted_band_n
    assert (lo, hi) == pytest.approx(r.closed_form_measured_n, abs=0.01)
    # The commanded-grip form: the index's measured force falls 0.1-0.25 N short of its
    # command (measured, seeds 0-3), which moves the band by that much.
    assert (lo, hi) == pytest.approx(r.closed_form_band_n, abs=0.3)
    assert r.predicted_state == want and r.predicted_outcome == "unique"
    assert r.predicted_pivot_error_mm < 1e-6
    # The simulated state: the pivot's contact slips under 2 mm (material velocity relative
    # to its fingertip, integrated: 0.0 mm measured), the other over it (5-9 mm).
    assert r.simulated_state == want, r.slip_mm
    # The motion is a rotation about the pivot's contact: the instantaneous centre, relative
    # to the fingertip, within PIVOT_TOL_M (0.02-0.08 mm median measured), the can's material
    # point there at under 1 % of its rim speed (0.06-0.23 % measured).
    assert r.measured_ticks >= 20
    assert r.pivot_error_mm <= 1e3 * cv.PIVOT_TOL_M
    assert r.pivot_speed_ratio < 0.01
    assert r.axis_error_deg <= cv.AXIS_TOL_DEG   # 0.8-4.7 deg measured
    # The onset: within 10 % of the top of the predicted band (less the detection lag).
    tol = cv.ONSET_TOL_REL * r.predicted_onset_n
    assert r.predicted_onset_n - r.onset_lag_n - tol <= r.onset_n <= r.predicted_onset_n + tol


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_can_pivots_about_the_thumb_at_the_predicted_grip(seed):
    r = run("thumb", seed)
    _the_pivot_is_the_predicted_one(r)
    # Caught again: the final angle within 5 deg of the target, held at the end.
    assert r.held and abs(r.final_deg - r.target_deg) <= 5.0
    assert r.ok, r.missed


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_the_can_pivots_about_the_index_at_the_predicted_grip(seed):
    _the_pivot_is_the_predicted_one(run("index", seed))


@pytest.mark.xfail(strict=True, reason="the index pivot is not caught again: when the grip is "
                   "raised after the thumb (the stiff FULCRUM) has slid, the thumb loses the can "
                   "and it leaves the pinch (seeds 0-3, measured; a 0.05-0.2 s raise ramp, a "
                   "raise at 3 deg or to 6-7 N do not catch it either)")
@pytest.mark.parametrize("seed", [0, 1])
def test_the_index_pivot_is_caught_again(seed):
    r = run("index", seed)
    assert r.held and abs(r.final_deg - r.target_deg) <= 5.0


def test_cli_controlled_pivot(tmp_path, capsys):
    import json

    from dexhand import cli

    with pytest.raises(SystemExit) as e:
        cli.main(["run", "controlled-pivot", "--help"])
    assert e.value.code == 0
    assert "chosen contact" in capsys.readouterr().out
    assert cli.main(["run", "controlled-pivot", "--tilt", "0"]) == 2
    assert cli.main(["run", "controlled-pivot", "--tilt", "70", "--plot", ""]) == 2
    js = tmp_path / "pivot.json"
    png = tmp_path / "pivot.png"
    assert cli.main(["run", "controlled-pivot", "--plot", str(png), "--json", str(js)]) == 0
    d = json.loads(js.read_text())
    assert d["task"] == "controlled-pivot" and d["simulated_state"] == 23
    assert d["state_agrees"] and d["pivot_error_mm"] <= 5.0 and not d["missed"]
    assert png.stat().st_size > 0
