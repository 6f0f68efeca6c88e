"""dexhand.slip (seed 000 ch. 2-6) from Python. Expected values: the seed's own numbers
(Salisbury fingertip, eq. 6.19; 4^3 constraint states, sec. 2.6), equilibrium of the
grasp forces (eq. 4.4) with their lines through the focus (eq. 4.17), a brute-force
membership test of the permissible-twist cone against the basis wrenches (eq. 2.31),
and the closed-form regions of the sec. 7.2 block (dexhand.slip.examples, derived by hand
there)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dexhand import slip
from dexhand.slip.examples import (block_boundaries, block_example, block_state_closed_form,
                                   can_example, can_state_closed_form, spin_example)

INCH, POUND = 0.0254, 4.4482216152605
PSI = POUND / INCH**2


def test_basis_wrenches_and_contact_numbers():
    assert len(slip.basis_wrenches(1)) == 7  # soft finger
    assert len(slip.basis_wrenches(slip.ContactType.POINT_WITH_FRICTION)) == 5
    assert [list(w) for w in slip.basis_wrenches(3)] == [[0, 0, -1, 0, 0, 0]]
    assert slip.basis_wrenches(4) == []
    with pytest.raises(ValueError, match="not one of 1..8"):
        slip.basis_wrenches(9)
    assert len(slip.all_constraint_states(3)) == 64  # sec. 2.6


def test_classify_twist_with_tolerance_band():
    w = np.array([0, 0, -1, 0, 0, 0.0])  # the push of a frictionless point contact
    assert slip.classify_twist(w, [0, 0, -1, 0, 0, 0]) == "repelling"  # lifts off
    assert slip.classify_twist(w, [0, 0, 1, 0, 0, 0]) == "contrary"   # presses in
    assert slip.classify_twist(w, [1, 0, 0, 0, 0, 0]) == "reciprocal"
    assert slip.classify_twist(w, [0, 0, 0.01, 0, 0, 0], tol=0.02) == "reciprocal"


def test_permissible_twists_exact_membership_matches_basis_wrenches():
    rng = np.random.default_rng(16)
    pts = np.array([[-0.03, 0, 0], [0.01, 0.03, 0], [0, 0, 0.02]])
    nrm = np.array([[-1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]])
    state = [3, 3, 3]  # three independent half-spaces: about 1/8 of random twists inside
    cone = slip.permissible_twists(pts, nrm, state)
    rows = []
    for p, n, c in zip(pts, nrm, state):
        f = slip.contact_frame(p, n)
        rows += [f.apply_to_wrench(w) for w in slip.basis_wrenches(c)]
    rows = np.array(rows)
    inside = 0
    for _ in range(500):
        t = rng.normal(size=6)
        v = rows @ t
        if np.min(np.abs(v)) < 1e-9:
            continue
        assert cone.contains(t) == bool(np.all(v >= 0))
        inside += bool(np.all(v >= 0))
    assert inside > 20
    g = cone.generators()
    for r in g.rays:
        assert np.all(rows @ r >= -1e-12)
    for l in g.lineality:
        assert np.allclose(rows @ l, 0, atol=1e-12)


def test_preferred_twists_unique_slide():
    # Three frictionless contacts fix v_x and w_z of a planar block; gravity -y: one twist.
    pts = np.array([[-0.03, 0, 0], [0.03, 0.01, 0], [0.03, -0.01, 0]])
    nrm = np.array([[-1.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0]])
    cone = slip.permissible_twists(pts, nrm, [3, 3, 3]).intersect(slip.planar_motion_cone())
    m = slip.preferred_twists([0, -2.0, 0, 0, 0, 0], cone)
    assert m.outcome == slip.SlipOutcome.UNIQUE_TWIST
    assert np.allclose(m.twist, [0, -1, 0, 0, 0, 0])
    assert slip.preferred_twists([1.0, 0, 0, 0, 0, 0], cone).outcome == slip.SlipOutcome.HELD


def test_grasp_force_three_sums_to_zero_and_points_at_the_focus():
    r = 0.04
    ang = np.array([0.0, 2.2, 4.1])
    nrm = np.stack([np.cos(ang), np.sin(ang), 0 * ang], axis=1)
    pts = r * nrm
    focus = np.array([0.003, -0.002, 0.0])
    f = slip.grasp_force_three(pts, nrm, focus, 10.0)
    assert f.shape == (3, 3)
    assert np.allclose(f.sum(axis=0), 0, atol=1e-12)
    assert np.allclose(sum(np.cross(p, fi) for p, fi in zip(pts, f)), 0, atol=1e-13)
    for p, fi in zip(pts, f):
        d = (focus - p) / np.linalg.norm(focus - p)
        assert np.linalg.norm(np.cross(d, fi)) < 1e-12
        assert fi @ d > 0  # pushes toward the focus (it is inside the triangle)
    assert np.isclose(np.linalg.norm(f, axis=1).sum(), 10.0)
    f2 = slip.grasp_force_two(pts[:2] * [1, 0, 0], [[1, 0, 0], [-1, 0, 0]], 4.0)
    assert np.allclose(f2.sum(axis=0), 0)


def test_hertz_salisbury_fingertip_eq_6_19():
    E, nu, R = 40000 * PSI, 0.45, 0.5 * INCH
    for F_lb in (0.5, 1.0, 4.0):
        F = F_lb * POUND
        a_in = slip.hertz_contact_radius(F, R, E, nu) / INCH
        assert a_in / F_lb ** (1 / 3) == pytest.approx(0.020, abs=5e-4)
        M = slip.hertz_max_twisting_moment(F, 1.0, R, E, nu) / (POUND * INCH)
        assert M / F_lb ** (4 / 3) == pytest.approx(1.15e-2, abs=5e-5)
    with pytest.raises(ValueError, match="Poisson"):
        slip.hertz_contact_radius(1.0, R, E, 0.6)


def test_contact_wrenches_balance_the_external_wrench():
    pts = np.array([[-0.03, 0, 0], [0.03, 0, 0]])
    nrm = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    k = [np.array([1000, 1000, 2000, 0, 0, 0.05])] * 2
    we = np.array([0.3, -2.0, 0, 0, 0, 0.01])
    g = slip.grasp_force(pts, nrm, 6.0)
    cw = slip.contact_wrenches(pts, nrm, k, we, g.contact_wrenches)
    total = we.copy()
    for p, n, w in zip(pts, nrm, cw.contact_wrenches):
        total += slip.contact_frame(p, n).apply_to_wrench(w)
    assert np.allclose(total, 0, atol=1e-12)


def test_block_constraint_state_map_matches_closed_form():
    ex = block_example()
    thetas = np.linspace(-np.pi / 2, np.pi / 2, 31)
    mags = np.linspace(0, 2.5 * ex.weight / ex.mu, 41)
    m = slip.constraint_state_map(ex.grasp, ex.unit_grasp_wrenches, mags,
                                  [ex.gravity(t) for t in thetas])
    codes = np.asarray(m.codes)
    checked = 0
    for j, t in enumerate(thetas):
        b = block_boundaries(t)
        for i, mg in enumerate(mags):
            if min(abs(mg - v) for v in b.values()) < 1e-9:
                continue
            assert codes[j, i] == block_state_closed_form(t, mg), (t, mg)
            checked += 1
    assert checked > 1200
    # The inverse question at theta = 0.3: both fingers slide for m_g in (lo, hi].
    t = 0.3
    b = block_boundaries(t)
    band = slip.grasp_force_range(ex.grasp, ex.unit_grasp_wrenches, ex.gravity(t), [3, 3], 0, 20)
    assert len(band) == 1
    assert band[0][0] == pytest.approx(max(b["lift1"], b["lift2"], 0), abs=1e-9)
    assert band[0][1] == pytest.approx(min(b["slide1"], b["slide2"]), abs=1e-9)


def test_can_constraint_state_map_matches_closed_form():
    # Sec. 7.3 (numbers and the hand derivation in dexhand.slip.examples): eq. 4.23's
    # magnitudes against the barycentric closed form, and the map against the closed form.
    ex = can_example()
    focus = np.array([0.004, -0.003, 0.0])
    g = slip.grasp_force(ex.points, ex.normals, 5.0, focus)
    A = np.vstack([ex.points[:, :2].T, np.ones(3)])
    lam = np.linalg.solve(A, [focus[0], focus[1], 1.0])
    d = np.linalg.norm(focus - ex.points, axis=1)
    assert np.allclose(g.magnitudes, 5.0 * lam * d / np.sum(lam * d), atol=1e-12)
    mags = np.linspace(0.0, 12.0, 61)
    seen, checked = set(), 0
    for xg in np.linspace(-0.012, 0.012, 13):
        f = [xg, 0.0, 0.0]
        m = slip.constraint_state_map(ex.grasp, ex.unit_grasp_wrenches(f), mags,
                                      [ex.external_wrench()])
        for i, mg in enumerate(mags):
            code, margin = can_state_closed_form(ex, f, mg)
            if margin < 1e-9:
                continue
            assert int(np.asarray(m.codes)[0, i]) == code, (xg, mg)
            seen.add(code)
            checked += 1
    assert checked > 700
    assert {111, 333, 113, 131} <= seen
    # All three slide ([3, 3, 3]): the can slides down its axis and spins about it; both are
    # finite motions on its cylinder (eq. 2.43), so eq. 3.2 leaves more than one twist.
    st = slip.state_motion(ex.grasp, [slip.contact_type(3)] * 3, ex.external_wrench())
    assert st.outcome == slip.SlipOutcome.MULTIPLE_TWISTS
    # Held when all three stick as soft fingers.
    st = slip.state_motion(ex.grasp, [slip.contact_type(1)] * 3, ex.external_wrench())
    assert st.outcome == slip.SlipOutcome.HELD


def test_can_spin_between_two_fingers_band_matches_closed_form():
    # Ch. 8 (numbers and derivation in dexhand.slip.examples.spin_example): the Hertz
    # twisting limit sets the upper end of the band where the can spins about the line
    # through the fingers; grasp_force_range finds it as a root of |m_z|^3 = beta^3 F^4.
    ex = spin_example()
    b = ex.boundaries()
    assert b["slide"] < b["twist"]  # the band exists for these numbers
    we = ex.external_wrench()
    spin = slip.grasp_force_range(ex.grasp, ex.unit_grasp_wrenches, we, [2, 2], 0.0, 100.0)
    assert len(spin) == 1
    assert spin[0][0] == pytest.approx(b["slide"], rel=1e-9)
    assert spin[0][1] == pytest.approx(b["twist"], rel=1e-9)
    held = slip.grasp_force_range(ex.grasp, ex.unit_grasp_wrenches, we, [1, 1], 0.0, 100.0)
    assert held == [pytest.approx((b["twist"], 100.0), rel=1e-9)]
    # In the band, eq. 3.2 leaves the one twist: rotation about the contact line (x), in
    # the sense gravity's moment (e W about x, the centroid beyond the line) turns it.
    mid = 0.5 * (b["slide"] + b["twist"])
    wg = [mid * w for w in ex.unit_grasp_wrenches]
    state = slip.constraint_state(ex.grasp, wg, we)
    assert state == [2, 2]
    st = slip.state_motion(ex.grasp, [slip.contact_type(c) for c in state], we)
    assert st.outcome == slip.SlipOutcome.UNIQUE_TWIST
    twist = np.asarray(st.twist)
    axis = twist[3:] / np.linalg.norm(twist[3:])
    assert np.allclose(np.abs(axis), [1, 0, 0], atol=1e-12)
    # The rotation axis is the contact line: v at a contact point is zero.
    p = np.array([0.033, -ex.offset, 0.0])
    assert np.allclose(twist[:3] + np.cross(twist[3:], p), 0, atol=1e-12)
    assert twist @ we > 0  # gravity does positive work on it (eq. 3.1)


def test_slip_maps_script_writes_pngs(tmp_path):
    script = Path(__file__).resolve().parents[2] / "scripts" / "slip_maps.py"
    r = subprocess.run([sys.executable, str(script), str(tmp_path)], capture_output=True,
                       text=True, check=True)
    for name in ("slip_block_map.png", "slip_can_map.png"):
        out = tmp_path / name
        assert out.stat().st_size > 10000
        assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "33:" in r.stdout and "333:" in r.stdout  # the both- and all-slide regions
    assert (tmp_path / "slip_spin_map.png").stat().st_size > 10000


def test_stub_lists_every_binding_of_the_slip_submodule():
    # python/dexhand/_core.pyi keeps `class slip` in step with bind_slip.cpp.
    import ast

    from dexhand import _core

    stub = Path(__file__).resolve().parents[2] / "python" / "dexhand" / "_core.pyi"
    tree = ast.parse(stub.read_text())
    cls = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "slip")
    stubbed = {n.name for n in cls.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    bound = {n for n in dir(_core.slip) if not n.startswith("_")}
    assert bound == stubbed, (bound - stubbed, stubbed - bound)
