"""dexhand grasp analysis and force distribution from Python (bind_grasp.cpp).

Where the expected values come from:
- G is rebuilt here from first principles (force columns n, t, o; moments (c - p) x f);
- closed forms: dim N(G) = 3 (N - 2) + U (seed 000 eq. 4.27), frictionless contacts on a
  sphere are never force closure, the symmetric three-finger grasp with mu = 0.5 is;
- the force-distribution QP against a SECOND solver: the Python osqp 1.x package on the
  plain lambda-space formulation (G lambda = -w as equality rows, our pyramids and
  torsion rows rebuilt here from their documented geometry), solved to 1e-11 and
  polished, and scipy's HiGHS LP for feasibility; hard fingers alone and mixed with soft
  and frictionless contacts;
- Ferrari-Canny against a brute-force facet enumeration.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import scipy.optimize
import scipy.sparse as sp
from scipy.linalg import null_space

import dexhand

R_SPHERE = 0.03


def sphere_contact(az: float, el: float, mu: float = 0.5, model: str = "hard", mu_t: float = 0.0) -> dexhand.Contact:
    p = R_SPHERE * np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    return dexhand.Contact(p, -p, model=model, mu=mu, mu_torsion=mu_t)


def equator(n: int, mu: float = 0.5, model: str = "hard") -> dexhand.Grasp:
    return dexhand.Grasp([sphere_contact(2 * math.pi * i / n, 0.0, mu, model) for i in range(n)])


def grasp_matrix_first_principles(g: dexhand.Grasp) -> np.ndarray:
    cols = []
    origin = g.object_pose[:3, 3]
    for c in g.contacts:
        r = c.point - origin
        axes = [c.normal, c.tangent, c.bitangent][: min(c.size, 3)]
        for a in axes:
            cols.append(np.r_[a, np.cross(r, a)])
        if c.size == 4:
            cols.append(np.r_[np.zeros(3), c.normal])
    return np.array(cols).T


# --- grasp maps and properties -------------------------------------------------------


def test_grasp_matrix_matches_first_principles_and_g_tilde_h() -> None:
    pose = np.eye(4)
    pose[:3, 3] = [0.01, -0.005, 0.002]
    g = dexhand.Grasp(
        [sphere_contact(0.0, 0.2), sphere_contact(2.0, -0.1, model="soft", mu_t=0.01), sphere_contact(4.0, 0.3, model="frictionless")],
        object_pose=pose,
    )
    G = g.grasp_matrix()
    assert G.shape == (6, 3 + 4 + 1)
    np.testing.assert_allclose(G, grasp_matrix_first_principles(g), atol=1e-14)
    np.testing.assert_allclose(G, g.complete_grasp_matrix() @ g.selection_matrix().T, atol=1e-14)


@pytest.mark.parametrize(("n", "dim"), [(2, 1), (3, 3), (4, 6), (5, 9)])
def test_internal_force_dimension_is_3_n_minus_2_plus_u(n: int, dim: int) -> None:
    # Seed 000 eq. 4.27: U = 1 for two opposing fingers (the axial twist), else 0.
    g = equator(n) if n != 4 else dexhand.Grasp([sphere_contact(a, e) for a, e in [(0.1, 0.5), (2.0, -0.2), (3.1, -0.3), (4.3, -0.1)]])
    N = g.internal_force_basis()
    assert N.shape[1] == dim
    np.testing.assert_allclose(g.grasp_matrix() @ N, 0.0, atol=1e-12)
    assert g.is_non_indeterminate() == (n >= 3)
    assert g.is_graspable()
    if n == 2:
        # Two opposing fingers cannot resist a torque about their common axis (x).
        np.testing.assert_allclose(g.grasp_matrix().T @ [0, 0, 0, 1, 0, 0], 0.0, atol=1e-14)
        assert g.min_singular_value() < 1e-12


def test_force_closure_closed_forms() -> None:
    rng = np.random.default_rng(5)
    for n in range(2, 10):
        cs = [sphere_contact(rng.uniform(0, 2 * math.pi), rng.uniform(-1.3, 1.3), model="frictionless") for _ in range(n)]
        assert not dexhand.Grasp(cs).is_force_closure()
    assert equator(3, mu=0.5).is_force_closure()
    res = equator(3, mu=0.5).force_closure()
    assert res and res.rank == 6
    assert res.margin >= 0.5 / 3 / math.sqrt(1.25) - 1e-6  # the equal squeeze's margin
    assert not equator(3, mu=0.0).is_force_closure()
    assert not equator(2, mu=0.9).is_force_closure()


def test_hand_jacobian_is_dual_to_fingertip_forces() -> None:
    hand = dexhand.utah_mit_hand()  # the bundled URDF ships with the package: missing = failure
    lo, hi = hand.joint_limits()
    q = 0.5 * (lo + hi)
    fingers = ["thumb", "index", "middle"]
    tips = [hand.fingertip_pose(f, q)[:3, 3] for f in fingers]
    rng = np.random.default_rng(6)
    cs = [dexhand.Contact(p + 0.005 * rng.normal(size=3), rng.normal(size=3)) for p in tips]
    g = dexhand.Grasp(cs)
    J = g.hand_jacobian(hand, q, fingers)
    assert J.shape == (9, 16)
    lam = rng.normal(size=9)
    tau = np.zeros(16)
    for i, (f, c) in enumerate(zip(fingers, cs)):
        F = c.frame @ lam[3 * i : 3 * i + 3]
        k = hand.finger_index(f)
        Jt = hand.fingertip_jacobian(f, q)
        tau[4 * k : 4 * k + 4] += Jt.T @ np.r_[F, np.cross(c.point - tips[i], F)]
    np.testing.assert_allclose(J.T @ lam, tau, atol=1e-12)
    assert isinstance(dexhand.is_non_defective(J), bool)
    with pytest.raises(ValueError, match="pinky"):
        g.hand_jacobian(hand, q, ["thumb", "index", "pinky"])
    with pytest.raises(ValueError):
        g.hand_jacobian(hand, q, ["thumb", "index"])


def test_bad_input_gives_clear_errors() -> None:
    with pytest.raises(ValueError, match="degenerate normal"):
        dexhand.Contact([0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match="not finite"):
        dexhand.Contact([math.nan, 0, 0], [0, 0, 1])
    with pytest.raises(ValueError, match="not finite"):
        dexhand.Contact([0, 0, 0], [0, math.inf, 1])
    with pytest.raises(ValueError, match="mu must be"):
        dexhand.Contact([0, 0, 0], [0, 0, 1], mu=-0.1)
    with pytest.raises(ValueError, match="mu_torsion"):
        dexhand.Contact([0, 0, 0], [0, 0, 1], model="soft", mu_torsion=-1.0)
    with pytest.raises(ValueError, match="unknown contact model"):
        dexhand.Contact([0, 0, 0], [0, 0, 1], model="sticky")
    with pytest.raises(ValueError, match="at least one contact"):
        dexhand.Grasp([])
    with pytest.raises(ValueError, match="cone_sides"):
        equator(3).ferrari_canny(cone_sides=2)
    with pytest.raises(ValueError, match="external_wrench"):
        dexhand.distribute_forces(equator(3), [0, 0, -1])
    r = dexhand.distribute_forces(equator(3), [0, 0, math.nan, 0, 0, 0])
    assert not r.feasible and r.status == dexhand.ForceStatus.BAD_INPUT and np.isnan(r.forces).all()


# --- Ferrari-Canny --------------------------------------------------------------------


def brute_force_epsilon(W: np.ndarray) -> float:
    best = math.inf
    found = False
    for idx in itertools.combinations(range(W.shape[1]), 6):
        P = W[:, idx]
        D = (P[:, 1:] - P[:, :1]).T
        u, s, vt = np.linalg.svd(D)
        if s[-1] < 1e-9:
            continue
        a = vt[-1]
        b = a @ P[:, 0]
        if b < 0:
            a, b = -a, -b
        if (W.T @ a).max() <= b + 1e-9:
            found = True
            best = min(best, b)
    return best if found and best > 1e-12 else 0.0


@pytest.mark.parametrize("mu", [0.4, 0.8])
def test_ferrari_canny_matches_brute_force(mu: float) -> None:
    g = dexhand.Grasp([sphere_contact(0.1, 0.4, mu), sphere_contact(2.2, -0.3, mu), sphere_contact(4.0, 0.1, mu)])
    W = g.primitive_wrenches(cone_sides=4)
    assert W.shape == (6, 12)
    assert g.ferrari_canny(cone_sides=4) == pytest.approx(brute_force_epsilon(W), abs=1e-9)
    # Primitive wrenches rebuilt here: G_i [1, mu cos phi_j, mu sin phi_j], moments / rho.
    rho = g.torque_length()
    G = g.grasp_matrix()
    mine = []
    for i in range(3):
        for j in range(4):
            ph = 2 * math.pi * j / 4
            w = G[:, 3 * i : 3 * i + 3] @ [1.0, mu * math.cos(ph), mu * math.sin(ph)]
            mine.append(np.r_[w[:3], w[3:] / rho])
    np.testing.assert_allclose(W, np.array(mine).T, atol=1e-14)


def test_ferrari_canny_is_zero_without_force_closure() -> None:
    assert equator(2).ferrari_canny() == 0.0
    assert equator(3, mu=0.5).ferrari_canny() > 0.0


# --- force distribution against a second solver ----------------------------------------


def pyramid(c: dexhand.Contact, L: int) -> np.ndarray:
    """Inscribed pyramid faces from their documented geometry (friction_cone.hpp)."""
    rows = []
    for k in range(L):
        th = 2 * math.pi * (k + 0.5) / L
        rows.append([-c.mu * math.cos(math.pi / L), math.cos(th), math.sin(th)])
    return np.array(rows)


def reference_problem(g: dexhand.Grasp, w: np.ndarray, f_min: float, f_max: float, L: int):
    """G, the cone rows C (C lambda <= 0: pyramid faces, and |m_n| <= mu_t f_n for soft
    fingers), and the normal-force selector E."""
    G = grasp_matrix_first_principles(g)
    m = G.shape[1]
    rows = []
    E = np.zeros((g.num_contacts, m))
    for i, c in enumerate(g.contacts):
        o = g.offset(i)
        E[i, o] = 1.0
        if c.model == dexhand.ContactModel.FRICTIONLESS:
            continue
        for face in pyramid(c, L):
            r = np.zeros(m)
            r[o : o + 3] = face
            rows.append(r)
        if c.model == dexhand.ContactModel.SOFT:
            for sign in (1.0, -1.0):
                r = np.zeros(m)
                r[o] = -c.mu_torsion
                r[o + 3] = sign
                rows.append(r)
    return G, np.array(rows).reshape(-1, m), E


def internal_units(g: dexhand.Grasp) -> np.ndarray:
    """sigma: lambda = sigma * lambda~; a soft finger's m_n is carried as m_n / mu_torsion
    (force_distribution.hpp), which is also the metric of its objective."""
    sigma = np.ones(g.num_forces)
    for i, c in enumerate(g.contacts):
        if c.model == dexhand.ContactModel.SOFT and c.mu_torsion > 0:
            sigma[g.offset(i) + 3] = c.mu_torsion
    return sigma


def reference_qp(g, w, f_min, f_max, desired, L=8):
    """min 1/2 |Pi lambda~ - lambda~_d|^2 (Pi: projector onto N(G diag(sigma))) s.t.
    G lambda = -w, C lambda <= 0, f_min <= f_n <= f_max, lambda = sigma * lambda~, solved by
    osqp (Python, 1.x) in lambda~ space with the balance as equality rows."""
    import osqp

    G, C, E = reference_problem(g, w, f_min, f_max, L)
    S = np.diag(internal_units(g))
    Gs = G @ S
    N = null_space(Gs)
    Pi = N @ N.T
    P = sp.csc_matrix(np.triu(Pi.T @ Pi))
    q = -Pi.T @ np.linalg.solve(S, desired)
    A = sp.csc_matrix(np.vstack([Gs, C @ S, E @ S]))
    lo = np.r_[-w, -np.inf * np.ones(C.shape[0]), f_min * np.ones(E.shape[0])]
    hi = np.r_[-w, np.zeros(C.shape[0]), f_max * np.ones(E.shape[0])]
    prob = osqp.OSQP()
    prob.setup(P, q, A, lo, hi, eps_abs=1e-11, eps_rel=1e-11, eps_prim_inf=1e-9, max_iter=400000, polishing=True, verbose=False)
    res = prob.solve(raise_error=False)
    res_x = S @ res.x if res.x is not None else None
    return res, res_x


def feasibility_margin(g, w, f_min, f_max, L=8) -> float:
    """max s: G lambda = -w, C lambda + s <= 0, f_min + s <= f_n <= f_max - s (HiGHS)."""
    G, C, E = reference_problem(g, w, f_min, f_max, L)
    m = G.shape[1]
    cost = np.r_[np.zeros(m), -1.0]
    A_ub = np.vstack([np.c_[C, np.ones(C.shape[0])], np.c_[-E, np.ones(E.shape[0])], np.c_[E, np.ones(E.shape[0])]])
    b_ub = np.r_[np.zeros(C.shape[0]), -f_min * np.ones(E.shape[0]), f_max * np.ones(E.shape[0])]
    A_eq = np.c_[G, np.zeros(6)]
    res = scipy.optimize.linprog(
        cost, A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=-w, bounds=[(None, None)] * m + [(None, 1.0)], method="highs"
    )
    assert res.status == 0
    return -res.fun


def random_case(rng: np.random.Generator, models: tuple[str, ...] = ("hard",)):
    n = int(rng.integers(3, 5))
    mu = float(rng.uniform(0.3, 1.0))
    while True:
        cs = [
            sphere_contact(rng.uniform(0, 2 * math.pi), rng.uniform(-0.8, 0.8), mu, model=str(rng.choice(models)), mu_t=0.005)
            for _ in range(n)
        ]
        g = dexhand.Grasp(cs)
        if g.rank() == 6 and g.min_singular_value() > 1e-3:
            break
    w = np.r_[rng.normal(scale=2.0, size=3), rng.normal(scale=0.03, size=3)]
    f_min = float(rng.uniform(0.0, 1.0))
    f_max = float(rng.uniform(2.0, 15.0))
    desired = np.zeros(g.num_forces)
    for i in range(n):
        desired[g.offset(i)] = rng.uniform(0.0, 3.0)
    return g, w, f_min, f_max, desired


@pytest.mark.parametrize("models", [("hard",), ("hard", "soft", "frictionless")])
def test_force_distribution_matches_a_second_solver_on_random_cases(models: tuple[str, ...]) -> None:
    rng = np.random.default_rng(11)
    feasible = infeasible = 0
    for _ in range(120):
        g, w, f_min, f_max, desired = random_case(rng, models)
        s = feasibility_margin(g, w, f_min, f_max)
        if abs(s) < 1e-4:
            continue  # too close to the feasibility boundary to call either way
        ours = dexhand.distribute_forces(g, w, f_min=f_min, f_max=f_max, desired_internal=desired)
        assert ours.feasible == (s > 0), (ours.status, s)
        if s > 0:
            feasible += 1
            ref, ref_x = reference_qp(g, w, f_min, f_max, desired)
            assert ref.info.status == "solved"
            np.testing.assert_allclose(ours.forces, ref_x, atol=1e-5)
            np.testing.assert_allclose(grasp_matrix_first_principles(g) @ ours.forces, -w, atol=1e-9)
            for i, c in enumerate(g.contacts):
                assert dexhand.cone_margin(c, ours.forces[g.offset(i) : g.offset(i) + c.size]) >= -1e-6
        else:
            infeasible += 1
            assert np.isnan(ours.forces).all()
            assert ours.status != dexhand.ForceStatus.SOLVED
    assert feasible >= 20 and infeasible >= 10, (feasible, infeasible)


def test_force_distribution_workspace_tracks_a_moving_grasp() -> None:
    # The same QP solved each tick with a persistent workspace agrees with the one-shot
    # solve, and with the second solver, along a slowly moving grasp.
    base = [(0.1, 0.5), (2.0, -0.2), (3.1, -0.3), (4.3, -0.1)]
    g = dexhand.Grasp([sphere_contact(a, e, 0.6) for a, e in base])
    fd = dexhand.ForceDistribution(g, time_limit_us=0.0)  # no wall-clock dependence in tests
    assert fd.num_variables == 6 and fd.num_constraints == 36
    for t in range(0, 400, 7):
        for i, (a, e) in enumerate(base):
            a2, e2 = a + 0.15 * math.sin(0.7e-3 * t * 30 + i), e + 0.1 * math.sin(0.5e-3 * t * 30 + 2 * i)
            p = R_SPHERE * np.array([math.cos(e2) * math.cos(a2), math.cos(e2) * math.sin(a2), math.sin(e2)])
            assert g.update_contact(i, p, -p)
        w = np.array([0.3 * math.sin(t / 50), 0.2, -0.981, 0.004, -0.003, 0.002 * math.cos(t / 40)])
        r = fd.solve(g, w, f_min=0.2, f_max=20.0)
        assert r.feasible, r.status
        ref, ref_x = reference_qp(g, w, 0.2, 20.0, np.zeros(12))
        np.testing.assert_allclose(r.forces, ref_x, atol=1e-5)
        assert r.balance_residual < 1e-9
        assert r.solve_time_us > 0.0


def test_pinch_closed_form_and_unbalanceable_torque() -> None:
    # Two fingers along x holding 0.2 kg: each carries 0.981 N of friction, the
    # gentlest grip puts it on the cone wall: f_n = 0.981 / mu (pyramid edge at 270 deg).
    g = equator(2, mu=0.5)
    r = dexhand.distribute_forces(g, [0, 0, -0.2 * 9.81, 0, 0, 0], f_min=0.1, f_max=50.0)
    assert r.feasible and r.polished
    np.testing.assert_allclose(r.forces[[0, 3]], 0.981 / 0.5, atol=1e-9)
    r = dexhand.distribute_forces(g, [0, 0, 0, 0.01, 0, 0])
    assert r.status == dexhand.ForceStatus.UNBALANCEABLE and not r.feasible


# ---- issue 11: force closure against LP certificates built here (scipy's HiGHS) ----


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _random_contact(rng: np.random.Generator, p: np.ndarray, n: np.ndarray) -> dexhand.Contact:
    kind = rng.choice(["hard", "soft_t", "soft_0", "frictionless"], p=[0.35, 0.3, 0.2, 0.15])
    mu = float(rng.uniform(0.1, 1.0))
    if kind == "frictionless":
        return dexhand.Contact(p, n, model="frictionless")
    if kind == "hard":
        return dexhand.Contact(p, n, model="hard", mu=mu)
    mu_t = float(rng.uniform(0.001, 0.01)) if kind == "soft_t" else 0.0
    return dexhand.Contact(p, n, model="soft", mu=mu, mu_torsion=mu_t)


def _property_grasps(count: int = 520, seed: int = 11) -> list[tuple[str, dexhand.Grasp]]:
    """Random grasps of 2-5 contacts and the near-degenerate families of issue 11."""
    rng = np.random.default_rng(seed)
    out: list[tuple[str, dexhand.Grasp]] = []
    families = ["random", "antipodal", "collinear", "one_face", "planar_ring"]
    while len(out) < count:
        fam = families[len(out) % len(families)]
        nc = int(rng.integers(2, 6))
        cs = []
        if fam == "random":
            for _ in range(nc):
                d = _unit(rng.normal(size=3))
                cs.append(_random_contact(rng, R_SPHERE * d, -d + 0.3 * rng.normal(size=3)))
        elif fam == "antipodal":  # two (or more) contacts on a line through the centre, +- 1e-4 rad
            d = _unit(rng.normal(size=3))
            for k in range(nc):
                dk = _unit((1 if k % 2 == 0 else -1) * d + 1e-4 * rng.normal(size=3) * (k > 1))
                cs.append(_random_contact(rng, R_SPHERE * dk, -dk))
        elif fam == "collinear":  # points on one line, normals perpendicular to it (+ 1e-4 tilt)
            a = _unit(rng.normal(size=3))
            for k in range(nc):
                nk = _unit(np.cross(a, rng.normal(size=3))) + 1e-4 * rng.normal(size=3)
                cs.append(_random_contact(rng, 0.01 * (k - nc / 2) * a - 0.02 * _unit(nk), nk))
        elif fam == "one_face":  # one shared normal (exactly), points on the face
            nrm = _unit(rng.normal(size=3))
            for _ in range(nc):
                cs.append(_random_contact(rng, -0.02 * nrm + 0.01 * np.cross(nrm, rng.normal(size=3)), nrm))
        else:  # planar ring: points on a circle, normals in its plane (+ 1e-4 tilt)
            for k in range(max(nc, 3)):
                ang = 2 * math.pi * k / max(nc, 3) + 0.2 * rng.normal()
                d = np.array([math.cos(ang), math.sin(ang), 0.0])
                cs.append(_random_contact(rng, R_SPHERE * d, -d + 1e-4 * rng.normal(size=3)))
        pose = np.eye(4)
        pose[:3, 3] = 0.005 * rng.normal(size=3)
        out.append((fam, dexhand.Grasp(cs, pose)))
    return out


def _closure_lp(g: dexhand.Grasp, sides: int, kind: str) -> tuple[int, float]:
    """rank of G over the components with nonzero width, and the LP optimum
    max s: G lambda = 0, sum f_n <= 1, f_n >= s, every face of the L-sided pyramid
    (inscribed: slope mu cos(pi / L); circumscribed: mu) and torsion bound >= s inside.
    Zero-width bounds (mu = 0, mu_torsion = 0) fix their components to 0."""
    G = g.grasp_matrix()
    m = g.num_forces
    n = m + 1
    A_eq, b_eq, A_ub, b_ub, keep = [], [], [], [], []
    for r in range(6):
        A_eq.append(np.concatenate([G[r], [0.0]]))
        b_eq.append(0.0)
    row = np.zeros(n)
    for i in range(g.num_contacts):
        row[g.offset(i)] = 1.0
    A_ub.append(row)
    b_ub.append(1.0)

    def fix(j: int) -> None:
        r = np.zeros(n)
        r[j] = 1.0
        A_eq.append(r)
        b_eq.append(0.0)

    for i, c in enumerate(g.contacts):
        o = g.offset(i)
        keep.append(o)
        r = np.zeros(n)
        r[o], r[m] = -1.0, 1.0
        A_ub.append(r)
        b_ub.append(0.0)
        if c.model == dexhand.ContactModel.FRICTIONLESS:
            continue
        if c.mu > 0:
            keep += [o + 1, o + 2]
            slope = c.mu * math.cos(math.pi / sides) if kind == "inscribed" else c.mu
            for k in range(sides):
                th = 2 * math.pi * (k + 0.5) / sides
                r = np.zeros(n)
                r[o], r[o + 1], r[o + 2], r[m] = -slope, math.cos(th), math.sin(th), 1.0
                A_ub.append(r)
                b_ub.append(0.0)
        else:
            fix(o + 1)
            fix(o + 2)
        if c.model == dexhand.ContactModel.SOFT:
            if c.mu_torsion > 0:
                keep.append(o + 3)
                for sg in (1.0, -1.0):
                    r = np.zeros(n)
                    r[o], r[o + 3], r[m] = -c.mu_torsion, sg, 1.0
                    A_ub.append(r)
                    b_ub.append(0.0)
            else:
                fix(o + 3)
    s = np.linalg.svd(G[:, keep], compute_uv=False)
    rank = int(np.sum(s > 1e-9 * max(1.0, s[0])))
    cost = np.zeros(n)
    cost[m] = -1.0
    res = scipy.optimize.linprog(cost, A_ub=np.array(A_ub), b_ub=b_ub, A_eq=np.array(A_eq), b_eq=b_eq,
                                 bounds=[(None, None)] * n, method="highs")
    assert res.status == 0, res.message
    return rank, -res.fun


def test_force_closure_agrees_with_pyramid_lp_certificates() -> None:
    """Issue 11: on 520 grasps, is_force_closure is True wherever the inscribed-pyramid
    LP certifies closure (s* > 1e-7, rank 6) and False wherever the circumscribed one
    refutes it (s* < 1e-9 or rank < 6); ferrari_canny > 0 exactly when force closure."""
    grasps = _property_grasps()
    assert len(grasps) >= 500
    certified_yes = certified_no = between = 0
    by_family: dict[str, list[int]] = {}
    for fam, g in grasps:
        rank, s_in = _closure_lp(g, 64, "inscribed")
        _, s_out = _closure_lp(g, 64, "circumscribed")
        r = g.force_closure()
        assert r.decided, fam
        fc = g.ferrari_canny()
        assert (fc > 0.0) == r.force_closure, (fam, fc, r.force_closure)
        if rank == 6 and s_in > 1e-7:
            certified_yes += 1
            assert r.force_closure, (fam, s_in)
        elif rank < 6 or s_out < 1e-9:
            certified_no += 1
            assert not r.force_closure, (fam, rank, s_out)
        else:
            between += 1
        by_family.setdefault(fam, [0, 0])[int(r.force_closure)] += 1
    # Both answers occur, and the references leave (almost) nothing undecided.
    assert certified_yes >= 50 and certified_no >= 200, (certified_yes, certified_no)
    assert between <= 5, between
    assert by_family["random"][1] > 0 and by_family["one_face"][1] == 0, by_family


def test_force_closure_and_ferrari_canny_repeat_exactly() -> None:
    """Issue 11 item 2: 20 calls on the same grasp give identical results (every 26th
    grasp of the property set, 20 grasps of all families)."""
    for _fam, g in _property_grasps()[::26]:
        first = g.force_closure()
        fc = g.ferrari_canny()
        for _ in range(19):
            r = g.force_closure()
            assert r.force_closure == first.force_closure and r.cone_sides == first.cone_sides
            assert r.margin == first.margin
            assert np.array_equal(r.internal_force, first.internal_force)
            assert np.array_equal(r.separating_wrench, first.separating_wrench)
            assert g.ferrari_canny() == fc


# --- the distribution's feasibility, decided exactly (distribution_feasibility.hpp) --


def _farkas_residuals(g: dexhand.Grasp, r, w: np.ndarray, f_min: float, f_max: float) -> tuple[float, float]:
    """|G^T u + A^T v|_inf and -w . u + b . v of the certificate, rows rebuilt here in the
    documented order (per contact: pyramid_rows, -f_n <= -f_min, f_n <= f_max)."""
    s = grasp_matrix_first_principles(g).T @ r.dual_balance
    gap = -w @ r.dual_balance
    row = 0
    for i, c in enumerate(g.contacts):
        o = g.offset(i)
        P = dexhand.pyramid_rows(c, r.cone_sides, r.kind)
        for k in range(P.shape[0]):
            assert r.dual_rows[row] >= 0.0
            s[o : o + c.size] += r.dual_rows[row] * P[k]
            row += 1
        s[o] -= r.dual_rows[row]
        gap -= f_min * r.dual_rows[row]
        row += 1
        if math.isfinite(f_max):
            s[o] += r.dual_rows[row]
            gap += f_max * r.dual_rows[row]
            row += 1
    assert row == len(r.dual_rows)
    return float(np.abs(s).max()), float(gap)


def _feasibility_margin_zero_width_aware(g, w, f_min, f_max, L=8) -> float:
    """feasibility_margin (HiGHS), but a zero-width row (|m_n| <= 0 f_n: soft, mu_t = 0)
    carries no margin s: it pins m_n = 0, and with s on it the margin could never be > 0."""
    G, C, E = reference_problem(g, w, f_min, f_max, L)
    m = G.shape[1]
    has_s = (np.abs(C[:, [g.offset(i) for i in range(g.num_contacts)]]).sum(axis=1) > 0).astype(float)
    cost = np.r_[np.zeros(m), -1.0]
    A_ub = np.vstack([np.c_[C, has_s], np.c_[-E, np.ones(E.shape[0])], np.c_[E, np.ones(E.shape[0])]])
    b_ub = np.r_[np.zeros(C.shape[0]), -f_min * np.ones(E.shape[0]), f_max * np.ones(E.shape[0])]
    res = scipy.optimize.linprog(
        cost, A_ub=A_ub, b_ub=b_ub, A_eq=np.c_[G, np.zeros(6)], b_eq=-w, bounds=[(None, None)] * m + [(None, 1.0)], method="highs"
    )
    if res.status == 2:  # infeasible for every s: the pinned rows and the balance alone exclude it
        return -math.inf
    assert res.status == 0
    return -res.fun


def test_osqp_infeasible_is_exactly_infeasible_and_exact_feasible_solves_are_in_the_cones() -> None:
    """150 seeded problems (3-4 contacts: hard, soft with and without torsion,
    frictionless). The loop's ForceDistribution (400 iterations, no time limit: a test
    has no wall-clock) against the exact LP: every OSQP `infeasible` must be exactly
    infeasible; every exact-feasible problem OSQP solves must have forces in the round
    cones and the pyramids. Both certificates re-checked here; the exact answer agrees
    with a scipy HiGHS margin LP built in the test (reference_problem) wherever HiGHS's
    margin is clear of the boundary."""
    rng = np.random.default_rng(1111)
    kind = dexhand.PyramidKind.INSCRIBED
    counts = {"exact_feasible": 0, "exact_infeasible": 0, "osqp_infeasible": 0, "osqp_solved_feasible": 0,
              "osqp_solved_exact_infeasible": 0, "osqp_not_converged_feasible": 0, "osqp_not_converged_infeasible": 0,
              "highs_checked": 0}
    for _ in range(150):
        n = int(rng.integers(3, 5))
        mu = float(rng.uniform(0.3, 1.0))
        while True:
            cs = []
            for _ in range(n):
                model = str(rng.choice(["hard", "soft", "soft", "frictionless"]))
                mu_t = float(rng.choice([0.0, 0.005]))
                cs.append(sphere_contact(rng.uniform(0, 2 * math.pi), rng.uniform(-0.8, 0.8), mu, model=model, mu_t=mu_t))
            g = dexhand.Grasp(cs)
            if g.rank() == 6 and g.min_singular_value() > 1e-3:
                break
        w = np.r_[rng.normal(scale=2.0, size=3), rng.normal(scale=0.03, size=3)]
        f_min = float(rng.uniform(0.0, 1.0))
        f_max = float(rng.uniform(2.0, 15.0))

        exact = dexhand.distribution_feasibility(g, w, f_min=f_min, f_max=f_max, cone_sides=8, kind=kind)
        fd = dexhand.ForceDistribution(g, cone_sides=8, kind=kind, time_limit_us=0.0, max_iter=400)
        ours = fd.solve(g, w, f_min=f_min, f_max=f_max)
        G = grasp_matrix_first_principles(g)
        if exact.feasible:
            counts["exact_feasible"] += 1
            x = exact.forces
            np.testing.assert_allclose(G @ x, -w, atol=1e-9)
            for i, c in enumerate(g.contacts):
                li = x[g.offset(i) : g.offset(i) + c.size]
                assert (dexhand.pyramid_rows(c, 8, kind) @ li <= 1e-12).all()
                assert f_min - 1e-12 <= li[0] <= f_max + 1e-12
        else:
            counts["exact_infeasible"] += 1
            assert not exact.unbalanceable  # rank 6 here
            res, gap = _farkas_residuals(g, exact, w, f_min, f_max)
            assert res <= 1e-9 * (1.0 + np.abs(exact.dual_rows).max() + np.abs(exact.dual_balance).max()), res
            assert abs(gap + 1.0) <= 1e-9, gap

        if ours.status == dexhand.ForceStatus.INFEASIBLE:
            counts["osqp_infeasible"] += 1
            assert not exact.feasible
        elif ours.status == dexhand.ForceStatus.SOLVED:
            # Within OSQP's tolerance a solved problem may lie just outside the exact
            # pyramids (none of these 150 does); its forces are still checked.
            counts["osqp_solved_feasible" if exact.feasible else "osqp_solved_exact_infeasible"] += 1
            tol = 1e-5 * max(1.0, np.abs(ours.forces).max())
            for i, c in enumerate(g.contacts):
                li = ours.forces[g.offset(i) : g.offset(i) + c.size]
                assert dexhand.cone_margin(c, li) >= -tol
                assert dexhand.zero_width_deviation(c, li) <= tol
                assert (dexhand.pyramid_rows(c, 8, kind) @ li <= tol).all()
                assert f_min - tol <= li[0] <= f_max + tol
        elif ours.status == dexhand.ForceStatus.MAX_ITERATIONS:
            counts["osqp_not_converged_feasible" if exact.feasible else "osqp_not_converged_infeasible"] += 1
        else:
            counts.setdefault(str(ours.status), 0)
            counts[str(ours.status)] += 1

        s = _feasibility_margin_zero_width_aware(g, w, f_min, f_max)
        if abs(s) > 1e-7:
            counts["highs_checked"] += 1
            assert exact.feasible == (s > 0), (s, exact.feasible)
    print(counts)
    assert counts["exact_feasible"] >= 30 and counts["exact_infeasible"] >= 30, counts
    assert counts["osqp_infeasible"] >= 10 and counts["osqp_solved_feasible"] >= 20, counts
    assert counts["highs_checked"] >= 140, counts
