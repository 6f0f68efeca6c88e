"""dexhand.envelop (seed 001) from Python: the sphere example of sec. 4.2, Theorem 1's
torque set with its certificates, Theorem 2, bad input, and the fig. 9 generator.
Expected values: exact LPs (a second route to the same sets), the certificates'
own arithmetic, and the committed fig. 9 data re-checked point by point."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from dexhand import Contact, envelop

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="module")
def ex():
    return envelop.sphere_envelop_example()


def joint_system(ex, taus):
    """Block-diagonal J^T V and total-wrench map of both T-fingers."""
    JtV, W, tau = [], [], []
    for f, t in zip(ex.fingers, taus):
        V = np.zeros((3 * f.num_contacts, 4 * f.num_contacts))
        for j, c in enumerate(f.contacts):
            V[3 * j:3 * j + 3, 4 * j:4 * j + 4] = envelop.polyhedral_cone_span(c, 4)
        JtV.append(f.jacobian.T @ V)
        W.append(envelop.total_wrench_map(f, ex.center) @ V)
        tau.append(t)
    from scipy.linalg import block_diag

    return block_diag(*JtV), np.hstack(W), np.concatenate(tau)


def test_theorem1_membership_matches_exact_lp_and_certificates(ex):
    region = envelop.desired_region(ex.planes)
    seen = {True: 0, False: 0}
    for t11, t12 in [(0.8, 0.04), (0.5, 0.02), (0.8, 0.15), (0.3, 0.0), (1.0, 0.2)]:
        taus = ex.torques(t11, t12)
        m = envelop.torque_set_membership(ex.fingers, taus, ex.center, region)
        JtV, W, tau = joint_system(ex, taus)
        K = JtV.shape[1]
        for h in range(region.force_normals.shape[1]):
            a = W.T @ np.concatenate([region.force_normals[:, h], np.zeros(3)])
            lp = envelop.exact_lp_maximize(-a, JtV, tau, -np.eye(K), np.zeros(K))
            assert lp.status == envelop.LpStatus.OPTIMAL
            assert -lp.value == pytest.approx(m.margins[h], abs=1e-9)
            assert m.hyperplane_holds[h] == (lp.value_sign <= 0)
        seen[m.in_set] += 1
        if not m.in_set:
            lam = np.concatenate(m.witness_lambda)
            assert np.allclose(JtV @ lam, tau, atol=1e-12) and lam.min() >= 0
            f = (W @ lam)[:3]
            assert region.force_normals[:, m.witness_hyperplane] @ f < 0
    assert seen[True] >= 2 and seen[False] >= 2


def test_theorem2_holds_near_the_mid_plane_and_fails_in_the_paper_layout(ex):
    near = envelop.sphere_envelop_example(math.pi / 36, 70 * math.pi / 180, 0.02)
    c = envelop.positive_manipulation(near.fingers, near.torques(0.8, 0.08), near.center,
                                      near.planes)
    assert c.force_in_region and c.case1 and c.holds and c.moment_edge1_max < 0
    p = envelop.positive_manipulation(ex.fingers, ex.torques(0.8, 0.04), ex.center, ex.planes)
    assert p.force_in_region and not p.holds and p.moment_edge1_max > 0


def test_theorem2_with_gravity_adds_the_weight_along_the_p_finger(ex):
    # Seed 001 sec. 4.1 after Theorem 2: the theorem holds if the T-total force plus the
    # gravity force in the tangential direction of the P-finger's surface is inside F^(d).
    # Expected: the force condition (i) is "min over the T-total set of a_h . f + a_h . g_t
    # >= 0" on every hyperplane a_h of the region, with the minima from
    # torque_set_membership (a second route: its own exact LPs) and g_t = g - (g . c_1) c_1.
    near = envelop.sphere_envelop_example(math.pi / 36, 70 * math.pi / 180, 0.02)
    taus = near.torques(0.8, 0.08)
    region = envelop.desired_region(near.planes)
    m = envelop.torque_set_membership(near.fingers, taus, near.center, region)
    N = np.asarray(region.force_normals)
    for scale in (0.0, 0.5, 2.0, 10.0, -10.0):
        plane = near.planes[0]
        g = scale * np.asarray(plane.up) + 3.0 * np.asarray(plane.push)  # the push part drops out
        expected = True
        for i, pl in enumerate(near.planes):
            c1 = np.asarray(pl.push)
            gt = g - (g @ c1) * c1
            expected &= bool(np.all(np.asarray(m.margins)[2 * i:2 * i + 2]
                                    + N[:, 2 * i:2 * i + 2].T @ gt >= 0))
        got = envelop.positive_manipulation(near.fingers, taus, near.center, near.planes,
                                            gravity_force=g)
        assert got.force_in_region == expected, scale
        for pl in near.planes:  # (ii) is the T-total moment alone, plane by plane
            one = envelop.positive_manipulation(near.fingers, taus, near.center, [pl],
                                                gravity_force=g)
            without = envelop.positive_manipulation(near.fingers, taus, near.center, [pl])
            assert one.moment_edge1_max == without.moment_edge1_max
            assert one.moment_edge2_min == without.moment_edge2_min
    # A weight pulling hard against the desired direction makes it fail (closed form: its
    # t_1 part, -10 N, is far more than the T-total set's push along t_1).
    down = envelop.positive_manipulation(near.fingers, taus, near.center, near.planes,
                                         gravity_force=-10.0 * np.asarray(near.planes[0].up))
    assert not down.force_in_region and not down.holds
    with pytest.raises(ValueError, match="gravity_force"):
        envelop.positive_manipulation(near.fingers, taus, near.center, near.planes,
                                      gravity_force=np.array([np.nan, 0, 0]))


def test_contact_force_set_vertices_and_empty_set(ex):
    f = ex.fingers[0]
    s = envelop.contact_force_set(f, np.array([0.7, 0.05]))
    assert not s.empty and s.bounded
    assert np.allclose(f.jacobian.T @ s.force_vertices, np.array([[0.7], [0.05]]), atol=1e-12)
    assert envelop.contact_force_set(f, np.array([-0.7, 0.05])).empty


def test_bad_input_is_named(ex):
    with pytest.raises(ValueError, match="no contact"):
        envelop.FingerContacts([], np.zeros((0, 2)))
    with pytest.raises(ValueError, match="tau has 3 entries"):
        envelop.contact_force_set(ex.fingers[0], np.ones(3))
    with pytest.raises(ValueError, match="unknown pyramid kind .sideways."):
        envelop.contact_force_set(ex.fingers[0], np.ones(2), 4, "sideways")
    with pytest.raises(ValueError, match="no T-finger"):
        envelop.total_force_set([], [], np.zeros(3))
    with pytest.raises(ValueError, match="orthogonal"):
        envelop.ProjectionPlane(np.array([1.0, 0, 0]), np.array([1.0, 0, 0]), 0.3, np.zeros(3),
                                np.zeros(3))
    soft = Contact(np.zeros(3), np.array([0, 0, 1.0]), "soft", 0.5, 0.01)
    with pytest.raises(ValueError, match="hard"):
        envelop.polyhedral_cone_span(soft, 4)
    with pytest.raises(ValueError, match="no constraint"):
        envelop.polyhedron_generators(np.zeros((0, 2)), np.zeros(0), np.zeros((0, 2)), np.zeros(0))


def test_fig9_generator_and_committed_data(tmp_path, ex):
    # A coarse run of the committed script: data and PNG appear, T_c is non-empty, the
    # projected T-total force set lies in F^(d) (both supporting lines).
    subprocess.run([sys.executable, str(HERE / "generate_envelop_fig9.py"), "--out",
                    str(tmp_path), "--step-scale", "4"], check=True, capture_output=True)
    assert (tmp_path / "envelop_fig9.png").stat().st_size > 10_000
    for data in (json.loads((tmp_path / "envelop_fig9.json").read_text()),
                 json.loads((HERE / "data" / "envelop_fig9.json").read_text())):
        assert np.array(data["paper_l_0.1"]["in_torque_set"]).any()
        assert np.array(data["l_0.02"]["theorem2_holds"]).any()
        xy = np.array(data["force_set"]["vertices_push_up"])
        phi = ex.friction_angle
        assert (xy[:, 0] >= -1e-9).all()
        assert (-math.sin(phi) * xy[:, 0] + math.cos(phi) * xy[:, 1] >= -1e-9).all()
    # The committed grid, re-decided at a sample of its points.
    g = json.loads((HERE / "data" / "envelop_fig9.json").read_text())["paper_l_0.1"]
    region = envelop.desired_region(ex.planes)
    rng = np.random.default_rng(9)
    for _ in range(12):
        i, j = rng.integers(len(g["tau11"])), rng.integers(len(g["tau12"]))
        m = envelop.torque_set_membership(ex.fingers, ex.torques(g["tau11"][i], g["tau12"][j]),
                                          ex.center, region, [np.zeros(2)] * 2,
                                          [np.array([1.0, 0.2])] * 2)
        assert m.in_set == g["in_torque_set"][i][j]
