"""dexhand-daemon's predicted constraint state over LCM (issue 16): the daemon's analysis
thread publishes seed 000's constraint state of the grasp it holds on
PREDICTED_CONSTRAINT_STATE, and it matches dexhand.slip run here on the same contacts.

Real parts: the daemon and `dexhand sim --lcm` as separate processes on udpm, ttl=0, a
port by pid (conftest.lcm_test_url); the block closed on and held as in test_daemon.py.

Where the expected values come from: the contacts, normals and estimated forces of the
GRASP_STATUS the daemon sent from the same tick (same state_seq), the block's mass from
dexhand.ObjectModel, gravity from config/daemon.yaml, mu and the twisting coefficient
from the config; the analysis is dexhand.slip's (the library through its bindings), the
frame is built here as the daemon documents it (palm axes at the centre of mass).

Stalls (this host stalls 10-140 ms at random): every wait counts messages, each bounded
by a generous timeout; nothing is timed. A stall only delays or drops a snapshot (the
triple buffer keeps the newest), which the counters say.
"""

from __future__ import annotations

import re
import time

import numpy as np
import pytest

import dexhand
from dexhand.bus import procs
from dexhand.bus.task_client import TaskClient

from conftest import lcm_test_url


def _built() -> bool:
    try:
        procs.daemon_path()
        return True
    except FileNotFoundError:
        return False


pytestmark = pytest.mark.skipif(not _built(), reason="dexhand-daemon not built")

CHANNEL = "PREDICTED_CONSTRAINT_STATE"
# config/daemon.yaml's daemon.constraint_state (the block against the fingertips) and
# controller.gravity.
MU, C_TWIST, K = 0.6, 2.8e-4, (1000.0, 2000.0, 0.05)
GRAVITY = np.array([0.0, 0.0, -9.81])


def _python_prediction(points, normals, forces, betas, load):
    """dexhand.slip's state, outcome and twist for these inputs (analysis frame A)."""
    from dexhand import slip

    k = np.array([K[0], K[0], K[1], 0.0, 0.0, K[2]])
    contacts = [slip.make_slip_contact(np.asarray(p), np.asarray(n), k, MU, b, slip.LocalSurface.plane())
                for p, n, b in zip(points, normals, betas)]
    g = slip.SlipGrasp(contacts, planar=False)
    gw = [np.array([0.0, 0.0, -f, 0.0, 0.0, 0.0]) for f in forces]
    state = slip.constraint_state(g, gw, np.asarray(load))
    types = [slip.contact_type(c) for c in state]
    mo = slip.state_motion(g, types, np.asarray(load))
    return tuple(int(c) for c in state), int(mo.outcome.value), np.asarray(mo.twist), bool(mo.finite_blocked)


def test_daemon_publishes_the_predicted_constraint_state_of_the_held_block(tmp_path):
    from dexhand.bus.udpm import Bus
    from dexhand_lcm import grasp_status_t, object_state_t, predicted_constraint_state_t

    url = lcm_test_url()
    log = tmp_path / "daemon.log"
    daemon = procs.start_daemon(url, log=log)
    sim = None
    tc = TaskClient(url)
    preds, statuses, objects, lowered = [], {}, [], []
    bus = Bus(url)
    bus.subscribe(CHANNEL, lambda ch, d: preds.append(predicted_constraint_state_t.decode(d)))
    bus.subscribe("GRASP_STATUS", lambda ch, d: (lambda m: statuses.__setitem__(m.state_seq, m))(
        grasp_status_t.decode(d)))
    bus.subscribe("OBJECT_STATE", lambda ch, d: objects.append(object_state_t.decode(d)))
    try:
        assert tc.wait_stats(lambda s: True, 30), log.read_text()
        # Before a grasp: the analysis runs and says there is none (fewer than 2 contacts).
        t0 = time.monotonic()
        while not preds and time.monotonic() < t0 + 60:
            bus.handle_timeout(50)
        assert preds, "no PREDICTED_CONSTRAINT_STATE before the grasp"
        assert preds[-1].status == predicted_constraint_state_t.STATUS_NO_GRASP, preds[-1].status
        # CLOSE before the sim starts (the block falls in IDLE), HOLD once the daemon held.
        tc.mode("CLOSE")
        sim = procs.start_sim(url, log=tmp_path / "sim.log")
        assert tc.wait_status(lambda s: s.mode == 2, 60), log.read_text()
        # Messages of HOLD whose tick's GRASP_STATUS arrived too: at least 8, counted, not timed.
        matched = []
        t0 = time.monotonic()
        while len(matched) < 8 and time.monotonic() < t0 + 120:
            bus.handle_timeout(50)
            while preds:
                m = preds.pop(0)
                if m.status == m.STATUS_ANALYSED and m.mode == 2:
                    matched.append(m)
        for _ in range(20):  # the GRASP_STATUS of the last ticks may still be on its way
            bus.handle_timeout(20)
        matched = [m for m in matched if m.state_seq in statuses]
        assert len(matched) >= 5, (len(matched), log.read_text())
        # Live: the grip dropped to f_min (0.3 N; the slip reflex raises it again as the
        # block slips): the analyses that follow, whatever they predict, until 15 of them
        # or the block is lost (in HOLD the distribution still carries the weight: measured,
        # it stays held and [1, 1, 1] is predicted at 0.3 N).
        tc.mode("HOLD", grip=0.3, wait=30)
        preds.clear()
        t0 = time.monotonic()
        while len(lowered) < 15 and time.monotonic() < t0 + 60:
            bus.handle_timeout(50)
            while preds:
                m = preds.pop(0)
                if m.status == m.STATUS_ANALYSED:
                    lowered.append(m)
                elif m.status == m.STATUS_NO_GRASP and lowered:
                    t0 = -1e9  # the block is lost: stop
    finally:
        bus.close()
        tc.close()
        rc = procs.stop_session(*( [sim] if sim else []), daemon, linger=0.2)[-1]
    assert rc == 0, log.read_text()

    mass = dexhand.ObjectModel.bundled("block").mass
    obj_z = np.array([o.position for o in objects])
    for m in matched:
        st = statuses[m.state_seq]
        # The contacts are the ones the daemon's controller reported in that tick.
        cs = [c for c in st.contacts if c.in_contact]
        assert [c.finger for c in cs] == list(m.finger), (list(m.finger), [c.finger for c in cs])
        assert m.num_contacts >= 3  # the block is held by the thumb, index and middle
        assert not m.pinch_frame
        com = np.asarray(m.com)
        # The centre of mass is the block's measured position: one of the OBJECT_STATEs the
        # sim sent (within 1 mm: a datagram this reader lost; the block is held still).
        assert np.min(np.linalg.norm(obj_z - com, axis=1)) < 1e-3, com
        assert m.mass == pytest.approx(mass, abs=0) and np.allclose(m.gravity, GRAVITY, atol=0)
        assert m.mu == MU and list(m.stiffness) == list(K)
        # The inputs, built here from GRASP_STATUS: palm axes at the COM, outward normals,
        # the estimated force along the inward normal, beta = c / F^(1/3) (eq. 6.17 with c F).
        pts = [np.asarray(c.point) - com for c in cs]
        nrm = [-np.asarray(c.normal) for c in cs]
        frc = [float(np.dot(c.force, c.normal)) for c in cs]
        bet = [C_TWIST / f ** (1.0 / 3.0) for f in frc]
        load = np.concatenate([mass * GRAVITY, np.zeros(3)])
        np.testing.assert_allclose(np.asarray(m.point), pts, atol=1e-12)
        np.testing.assert_allclose(np.asarray(m.normal), nrm, atol=1e-12)
        np.testing.assert_allclose(m.normal_force, frc, rtol=1e-12)
        np.testing.assert_allclose(m.beta, bet, rtol=1e-12)
        np.testing.assert_allclose(m.load, load, atol=1e-12)
        # The analysis: dexhand.slip on the inputs built here and on the ones published.
        state, outcome, twist, blocked = _python_prediction(pts, nrm, frc, bet, load)
        assert tuple(m.predicted) == state, (tuple(m.predicted), state, frc)
        assert m.predicted_code == int("".join(str(s) for s in state))
        assert m.outcome == outcome and m.finite_blocked == blocked, (m.outcome, outcome)
        assert _python_prediction(m.point, m.normal, m.normal_force, m.beta, m.load)[:2] == (state, outcome)
        if outcome == 1:  # palm axes at the COM: the twist is the library's
            np.testing.assert_allclose(m.twist, twist / np.linalg.norm(twist), atol=1e-9)
        elif not m.narrowed:
            assert np.all(np.asarray(m.twist) == 0.0)
    # The lowered grip: each published state is dexhand.slip's on the inputs published
    # with it, the twist too (unique: the library's, moved to the COM in palm axes).
    for m in lowered:
        state, outcome, twist, blocked = _python_prediction(m.point, m.normal, m.normal_force, m.beta, m.load)
        assert (tuple(m.predicted), m.outcome, m.finite_blocked) == (state, outcome, blocked), m.grip
        if outcome == 1:
            A = np.asarray(m.frame_axes).reshape(3, 3)
            r = A.T @ (np.asarray(m.com) - np.asarray(m.frame_origin))
            at_com = np.concatenate([A @ (twist[:3] + np.cross(twist[3:], r)), A @ twist[3:]])
            np.testing.assert_allclose(m.twist, at_com / np.linalg.norm(at_com), atol=1e-9)
    # The simulator holds the block in HOLD (test_daemon.py: it moves under 5 mm), and the
    # analysis of the forces that hold it predicts it held: every contact sticks.
    held = [m for m in matched if m.outcome == 0]
    text = log.read_text()
    print(f"\n[constraint] {len(matched)} matched; states {sorted({m.predicted_code for m in matched})}; "
          f"held {len(held)}; analysis {[round(m.analysis_us) for m in matched]} us; grip lowered: "
          f"{[(round(m.grip, 2), m.predicted_code, m.outcome) for m in lowered]}")
    assert len(held) == len(matched), [(m.predicted_code, m.outcome) for m in matched]
    # The stop summary counts them; none failed; the loop allocated nothing in a tick.
    s = re.search(r"constraint state: (\d+) analyses published \((\d+) analysed, (\d+) failed, "
                  r"(\d+) without a grasp", text)
    assert s, text
    published, analysed, failed, no_grasp = map(int, s.groups())
    assert failed == 0 and analysed >= len(matched) and published >= len(matched) + 1, s.group(0)
    # Each analysis is published unless a newer one replaced it first (a stall of the
    # publisher over a period of the analysis).
    assert published <= analysed + failed + no_grasp, s.group(0)
    assert "allocations in ticks: 0" in text, text
