"""dexhand.sweep and the tasks' summaries: real lock-step runs of the hold on real Ray
workers (2 CPUs), real Parquet files.

Where the expected values come from: determinism (the same sweep, and a trial rerun
alone through its printed `dexhand run` command, give the same numbers bit for bit but
for the wall-clock keys, DESIGN.md "Determinism"); the Wilson interval against scipy's
binomtest; a failing trial is one that raises (a friction below 0, rejected by
run_hold) or that cannot finish (1000 s simulated) inside its time limit.
"""

from __future__ import annotations

import json
import math
import os
import shlex
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")
pa = pytest.importorskip("pyarrow")

import dexhand.sweep as sweep  # noqa: E402
from dexhand.tasks import TIMING_KEYS, TaskParam, TaskSpec, get_task, register_task  # noqa: E402
from dexhand.tasks.registry import without_timing  # noqa: E402

DEXHAND = str(Path(sys.executable).with_name("dexhand"))
#: Short hold trials: 0.6 s simulated, a pull of up to 5 N for 0.3 s.
HOLD_FIXED = dict(duration=0.6, pull_start=0.2, pull_duration=0.3)
HOLD_SPACE = ["pull_force=0:5", "friction=0.2:1.0"]
WALL_COLUMNS = set(TIMING_KEYS) | {"wall_s"}


def comparable(table) -> list[dict]:
    """The rows without the wall-clock columns (everything else is deterministic)."""
    return [{k: v for k, v in r.items() if k not in WALL_COLUMNS} for r in table.to_pylist()]


@pytest.fixture(scope="module")
def ray_two_workers():
    ray.init(address="local", num_cpus=2, include_dashboard=False, log_to_driver=False,
             configure_logging=False, object_store_memory=80 * 1024 * 1024)
    yield
    ray.shutdown()


@pytest.fixture(scope="module")
def reference(ray_two_workers, tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep") / "hold.parquet"
    table = sweep.run("hold", HOLD_SPACE, trials=20, seed=5, fixed=HOLD_FIXED, workers=2, out=out)
    return table, out


def test_summary_same_seed_same_dict():
    spec = get_task("hold")
    p = dict(spec.defaults(), **HOLD_FIXED, pull_force=3.0, friction=0.4, seed=11)
    a, b = spec.summary(**p), spec.summary(**p)
    assert set(TIMING_KEYS) <= set(a)
    assert without_timing(a) == without_timing(b)
    for key in ("task", "object", "seed", "held", "completed", "outcome", "max_force_ratio",
                "qp_failures", "tendon_saturated_ticks", "tick_compute_us_p99"):
        assert key in a, key
    assert a["completed"] == (a["held"] and p["pull_start"] + p["pull_duration"] <= p["duration"])
    # A pull that outlasts the run is not ridden out: never "completed", even when held.
    c = spec.summary(**dict(p, pull_duration=5.0))
    assert not c["completed"]


def test_pinch_and_twiddle_summaries_are_deterministic():
    for name, p in (("pinch", dict(period=0.6)), ("twiddle", dict(period=1.0, angle=8.0))):
        spec = get_task(name)
        params = dict(spec.defaults(), **p, seed=3)
        a, b = spec.summary(**params), spec.summary(**params)
        assert without_timing(a) == without_timing(b), name
        # completed only when the target was met, not merely when the trajectory ran
        if a["completed"]:
            assert a["held"] and a["trajectory_ran"]
        assert a["outcome"] in ("held", "missed", "dropped")


def test_space_parsing_and_trials():
    d = sweep.parse_vary("mu=0.1:1:log")
    assert (d.kind, d.lo, d.hi) == ("log", 0.1, 1.0)
    assert sweep.parse_vary("object=block,card").values == ("block", "card")
    for bad in ("mu", "mu=1:0", "mu=0:1:lin", "mu=-1:1:log", "mu=a:1"):
        with pytest.raises(ValueError, match="--vary"):
            sweep.parse_vary(bad)
    dims = sweep.as_space(["a=0:1", "b=1:100:log", "c=x,y"])
    ten, five = sweep.make_trials(dims, 10, 3), sweep.make_trials(dims, 5, 3)
    assert ten[:5] == five  # trial i depends on (seed, i) only
    assert all(0 <= t["a"] < 1 and 1 <= t["b"] < 100 and t["c"] in ("x", "y") for t in ten)
    assert len({t["seed"] for t in ten}) == 10
    g = sweep.make_trials(sweep.as_space(["a=0:1", "c=x,y"]), None, 0, grid=3)
    assert [(t["a"], t["c"]) for t in g] == [(a, c) for a in (0.0, 0.5, 1.0) for c in "xy"]


def test_wilson_interval_against_scipy():
    from scipy.stats import binomtest

    for k, n in ((0, 10), (7, 20), (20, 20), (123, 400)):
        ci = binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
        lo, hi = sweep.wilson_interval(k, n)
        assert lo == pytest.approx(ci.low, abs=1e-9) and hi == pytest.approx(ci.high, abs=1e-9)


def test_worst_trials_rank_by_outcome_not_by_a_dropped_objects_force_ratio():
    # A dropped object's |f_t|/f_n blows up as f_n -> 0 (1.7e4 in a real hold sweep): the
    # old ranking put a drop first by its ratio alone, and a completed trial with a large
    # ratio above a slid one. Expected order (analysis.WORST_FIRST): error, dropped, slid,
    # missed, then the completed ones nearest to slipping (highest ratio) first.
    def row(trial, status="ok", outcome="held", ratio=0.2, completed=True, missed=""):
        return dict(trial=trial, status=status, error="boom" if status == "error" else "",
                    outcome=outcome, completed=completed, max_force_ratio=ratio,
                    missed=missed, command=f"dexhand run hold --seed {trial}", param_x=trial)
    rows = [row(0, ratio=0.31), row(1, outcome="dropped", ratio=1.7e4, completed=False,
                                    missed="held: the object was dropped"),
            row(2, outcome="slid", ratio=0.9, completed=False), row(3, ratio=0.34),
            row(4, status="error", outcome=None, ratio=None, completed=None),
            row(5, outcome="missed", ratio=0.25, completed=False, missed="level 2: 27.6 mm"),
            row(6, ratio=float("nan"))]
    s = sweep.summarize(rows, task="hold", worst=7)
    assert [w["trial"] for w in s["worst"]] == [4, 1, 2, 5, 6, 3, 0]
    lines = sweep.summary_lines(s)
    assert any("#1 dropped (held: the object was dropped)" in ln for ln in lines)
    assert any("#3 held (max |f_t|/f_n 0.34)" in ln for ln in lines)


def test_unknown_parameter_is_named_before_ray_starts():
    with pytest.raises(ValueError, match="no parameter 'mu'"):
        sweep.run("hold", ["mu=0:1"], trials=2)
    with pytest.raises(ValueError, match="unknown task 'juggle'"):
        sweep.run("juggle", [], trials=2)


def test_a_task_plugs_in_by_registering():
    spec = register_task(TaskSpec("test_noop", lambda x=1.0, seed=0: {"x": x}, (
        TaskParam("x", 1.0, float, "--x"), TaskParam("seed", 0, int, "--seed"))))
    assert get_task("test_noop") is spec
    assert spec.command({"x": 0.1, "seed": 2}) == "dexhand run test_noop --x 0.1 --seed 2 --plot ''"


def test_same_sweep_twice_same_table(reference, ray_two_workers):
    table, out = reference
    assert table.num_rows == 20
    assert set(table.column("status").to_pylist()) == {"ok"}
    assert table.column("trial").to_pylist() == list(range(20))
    again = sweep.run("hold", HOLD_SPACE, trials=20, seed=5, fixed=HOLD_FIXED, workers=2)
    assert comparable(again) == comparable(table)
    assert comparable(sweep.read_table(out)) == comparable(table)
    s = sweep.summarize(table)
    assert s["trials"] == 20 and 0 <= s["ci95"][0] <= s["rate"] <= s["ci95"][1] <= 1
    assert sweep.plot_map(table, out.with_suffix(".png")).stat().st_size > 0


def test_printed_command_reproduces_its_row(reference):
    table, out = reference
    row = table.to_pylist()[7]
    words = shlex.split(row["command"])
    assert words[:3] == ["dexhand", "run", "hold"]
    js = out.with_name("trial7.json")
    subprocess.run([DEXHAND, *words[1:], "--json", str(js)], check=False, capture_output=True,
                   timeout=600)
    alone = json.loads(js.read_text())
    assert without_timing(alone) == {k: row[k] for k in without_timing(alone)}


def test_kill_and_resume_loses_nothing(reference, ray_two_workers, tmp_path):
    table, _ = reference
    out = tmp_path / "hold.parquet"
    journal = out.with_name(out.name + ".journal.jsonl")
    cmd = [DEXHAND, "sweep", "hold", "--trials", "20", "--seed", "5", "--workers", "2",
           "--out", str(out), "--quiet", "--plot", ""]
    cmd += [a for v in HOLD_SPACE for a in ("--vary", v)]
    cmd += [a for k, v in HOLD_FIXED.items() for a in ("--set", f"{k}={v}")]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        # Kill once a few rows are in (polling the file, not a time limit on the sweep).
        while proc.poll() is None:
            if journal.exists() and len(journal.read_text().splitlines()) >= 1 + 6:
                break
            time.sleep(0.2)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
    kept = len([ln for ln in journal.read_text().splitlines()[1:] if ln.strip()])
    assert kept >= 6
    resumed = sweep.run("hold", HOLD_SPACE, trials=20, seed=5, fixed=HOLD_FIXED, workers=2,
                        out=out, resume=True)
    assert comparable(resumed) == comparable(table)
    assert comparable(sweep.read_table(out)) == comparable(table)
    # A resume of another sweep into the same file is refused.
    with pytest.raises(ValueError, match="another sweep"):
        sweep.run("hold", HOLD_SPACE, trials=21, seed=5, fixed=HOLD_FIXED, out=out, resume=True)


def _free_tcp_port() -> int:
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def ray_cluster_two_nodes():
    """A real two-node Ray cluster on loopback (`ray start --head`, then a second node
    joining it by address), one CPU each, in a temp dir of its own; yields the head's
    address. Torn down by its own processes only (never `ray stop`, which would stop
    every Ray on the machine, other suites' too)."""
    import tempfile
    ray_bin = str(Path(sys.executable).with_name("ray"))
    tmp = tempfile.mkdtemp(prefix="dxr", dir="/tmp")   # short: Ray's socket paths
    port = _free_tcp_port()
    address = f"127.0.0.1:{port}"
    common = ["--num-cpus=1", "--disable-usage-stats", "--node-ip-address=127.0.0.1",
              "--object-store-memory=80000000", f"--temp-dir={tmp}"]
    procs = []
    try:
        for extra in (["--head", f"--port={port}", "--include-dashboard=false"],
                      [f"--address={address}"]):
            procs.append(subprocess.Popen([ray_bin, "start", *extra, *common, "--block"],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                                          start_new_session=True))
            probe = ("import ray,sys; ray.init(address=sys.argv[1], log_to_driver=False); "
                     "print(sum(n['Alive'] for n in ray.nodes()))")
            want = len(procs)
            for _ in range(120):   # a bound, not a deadline: up to 2 min on a loaded machine
                r = subprocess.run([sys.executable, "-c", probe, address], capture_output=True,
                                   text=True, timeout=120)
                if r.returncode == 0 and r.stdout.strip().splitlines()[-1:] == [str(want)]:
                    break
                time.sleep(1.0)
            else:
                pytest.fail(f"the Ray cluster at {address} did not reach {want} nodes")
        yield address
    finally:
        for pr in procs:
            pr.terminate()
        subprocess.run(["pkill", "-TERM", "-f", tmp])
        time.sleep(2.0)
        subprocess.run(["pkill", "-KILL", "-f", tmp])
        for pr in procs:
            try:
                pr.wait(timeout=30)
            except subprocess.TimeoutExpired:
                pr.kill()
                pr.wait()


def test_sweep_on_a_ray_cluster_by_address_gives_the_local_rows(ray_cluster_two_nodes, reference,
                                                              tmp_path):
    # --address: the same sweep on a separate two-node cluster (processes of their own,
    # joined over loopback) gives the rows of the local run, trial for trial (trial i's
    # draws and seed come from (seed, i), so the first 6 of the reference's 20).
    out = tmp_path / "cluster.parquet"
    fixed = [a for k, v in HOLD_FIXED.items() for a in ("--set", f"{k}={v}")]
    vary = [a for v in HOLD_SPACE for a in ("--vary", v)]
    r = subprocess.run([sys.executable, "-m", "dexhand", "sweep", "hold", *vary, *fixed,
                        "--trials", "6", "--seed", "5", "--address", ray_cluster_two_nodes,
                        "--out", str(out), "--plot", ""],
                       capture_output=True, text=True, timeout=900)
    assert r.returncode in (0, 1), r.stdout + r.stderr
    got = comparable(sweep.read_table(out))
    table, _ = reference
    want = [row for row in comparable(table) if row["trial"] < 6]
    assert got == want


def test_failing_and_hanging_trials_are_recorded(ray_two_workers, tmp_path):
    # A 60 s limit: the short trials take about a second; the 1000 s one would take minutes.
    table = sweep.run("hold", ["friction=-1.0,0.6", "duration=0.4,1000.0"], grid=1,
                      fixed=dict(pull_force=0.0), workers=2, timeout=60.0,
                      out=tmp_path / "faults.csv")
    rows = {(r["param_friction"], r["param_duration"]): r for r in table.to_pylist()}
    assert len(rows) == 4
    for d in (0.4, 1000.0):
        assert rows[(-1.0, d)]["status"] == "error"
        assert "friction must be a finite number >= 0" in rows[(-1.0, d)]["error"]
    assert rows[(0.6, 0.4)]["status"] == "ok" and rows[(0.6, 0.4)]["held"]
    assert rows[(0.6, 1000.0)]["status"] == "timeout"
    s = sweep.summarize(table)
    assert (s["errors"], s["timeouts"], s["succeeded"]) == (2, 1, 1)
    assert math.isclose(s["rate"], 0.25)
    assert {w["trial"] for w in s["worst"][:3]} == {r["trial"] for r in rows.values()
                                                   if r["status"] != "ok"}


def test_cli_sweep_help_and_bad_vary():
    from dexhand.cli import main

    with pytest.raises(SystemExit) as e:
        main(["sweep", "--help"])
    assert e.value.code == 0
    assert main(["sweep", "hold", "--vary", "mu=0:1", "--trials", "2"]) == 2   # no such parameter
    assert main(["sweep", "hold", "--vary", "pull_force=1:0", "--trials", "2"]) == 2  # lo > hi


#: Short slip and torque-sense runs (about 0.5 s of wall time each): a 2 N pull ramped
#: over 0.5 s in 1.2 s simulated; two torque trials after 0.3 s of holding.
SLIP_FIXED = dict(duration=1.2, pull_start=0.3, ramp=0.5, force=2.0)
TORQUE_FIXED = dict(trials=2, settle=0.3)
#: Short pinch and twiddle runs (2.6 and 3.0 s simulated): the plant's mass and tension
#: noise reach them through report.task_simulation, as for hold, slip and torque-sense.
PINCH_FIXED = dict(period=0.6)
TWIDDLE_FIXED = dict(period=1.0, angle=8.0)


@pytest.mark.parametrize("name, fixed", [("slip", SLIP_FIXED), ("torque-sense", TORQUE_FIXED)])
def test_slip_and_torque_sense_summaries_are_deterministic(name, fixed):
    from dexhand.tasks import COMMON_KEYS

    spec = get_task(name)
    params = dict(spec.defaults(), **fixed, seed=3)
    a, b = spec.summary(**params), spec.summary(**params)
    assert set(COMMON_KEYS) | set(TIMING_KEYS) <= set(a)
    assert a["task"] == name and a["seed"] == 3
    assert without_timing(a) == without_timing(b)
    assert a["outcome"] in ("held", "slid", "missed", "dropped")
    assert a["completed"] == (a["outcome"] == "held")
    # flat values only: a row must fit a CSV
    assert all(v is None or isinstance(v, (bool, int, float, str)) for v in a.values())


@pytest.mark.parametrize("name, fixed, space", [
    ("slip", SLIP_FIXED, ["mass=0.05:0.3", "noise.tension=0:0.2", "reflex=True,False"]),
    ("torque-sense", TORQUE_FIXED, ["mass=0.05:0.3", "noise.tension=0:0.2"]),
    ("pinch", PINCH_FIXED, ["mass=0.05:0.3", "noise.tension=0:0.2"]),
    ("twiddle", TWIDDLE_FIXED, ["mass=0.05:0.3", "noise.tension=0:0.2"]),
])
def test_sweep_row_of_slip_and_torque_sense_reruns_from_its_command(name, fixed, space,
                                                                     ray_two_workers, tmp_path):
    table = sweep.run(name, space, trials=4, seed=2, fixed=fixed, workers=2,
                      out=tmp_path / f"{name}.csv")
    assert set(table.column("status").to_pylist()) == {"ok"}, table.column("error").to_pylist()
    rows = table.to_pylist()
    # noise.tension is the task's tension_noise (its alias); both plant values reach the run
    assert all(0.05 <= r["param_mass"] < 0.3 and r["mass"] == r["param_mass"] for r in rows)
    assert all(0 <= r["param_tension_noise"] < 0.2 for r in rows)
    again = sweep.run(name, space, trials=4, seed=2, fixed=fixed, workers=2)
    assert comparable(again) == comparable(table)
    row = rows[1]
    words = shlex.split(row["command"])
    assert words[:3] == ["dexhand", "run", name] and "--mass" in words
    js = tmp_path / "alone.json"
    subprocess.run([DEXHAND, *words[1:], "--json", str(js)], check=False, capture_output=True,
                   timeout=600)
    alone = without_timing(json.loads(js.read_text()))
    alone.pop("trials", None)  # torque-sense's per-trial list: in the JSON, not in a row
    assert alone == {k: row[k] for k in alone}


@pytest.mark.parametrize("name, fixed", [("slip", SLIP_FIXED), ("torque-sense", TORQUE_FIXED),
                                         ("hold", dict(HOLD_FIXED, pull_force=3.0)),
                                         ("pinch", PINCH_FIXED), ("twiddle", TWIDDLE_FIXED)])
def test_mass_tension_noise_and_size_change_the_run(name, fixed):
    spec = get_task(name)
    base = dict(spec.defaults(), **fixed, seed=4)
    ref = without_timing(spec.summary(**base))
    # the block's URDF mass is 0.1404 kg, the noise default 0.03 N, its size 1: each changed alone
    for change in (dict(mass=0.25), dict(tension_noise=0.15), dict(size=1.15)):
        d = without_timing(spec.summary(**dict(base, **change)))
        moved = {k for k in d if d[k] != ref[k]} - set(change)
        assert moved, change  # the physics or the sensing differ, not only the echo


def test_set_object_mass_sets_pybullet_mass_and_scales_inertia():
    import pybullet as p

    from dexhand.tasks.report import task_simulation

    sim = task_simulation("block", 0)
    try:
        m0, _, i0 = p.getDynamicsInfo(sim.object_id, -1, physicsClientId=sim.world.client)[:3]
    finally:
        sim.close()
    sim = task_simulation("block", 0, mass=0.3)
    try:
        m, _, i = p.getDynamicsInfo(sim.object_id, -1, physicsClientId=sim.world.client)[:3]
    finally:
        sim.close()
    assert m == pytest.approx(0.3) and sim.object_mass == 0.3
    assert i == pytest.approx([0.3 / m0 * x for x in i0])  # a uniform body: I scales with m
    with pytest.raises(ValueError, match="mass must be"):
        task_simulation("block", 0, mass=0.0)


def test_slip_command_writes_switches_and_negative_directions():
    from dexhand.tasks.task_cli import add_slip_arguments
    import argparse

    spec = get_task("slip")
    cmd = spec.command(dict(spec.defaults(), reflex=False, direction="-1,0,0", mass=0.2))
    words = shlex.split(cmd)
    assert "--no-reflex" in words and "--direction=-1,0,0" in words
    assert "--no-reflex" not in spec.command(spec.defaults())
    # the words parse back to the same values with dexhand run slip's own parser
    p = argparse.ArgumentParser()
    add_slip_arguments(p)
    args = p.parse_args(words[3:])
    assert (args.no_reflex, args.direction, args.mass) == (True, "-1,0,0", 0.2)


def test_scaled_object_aabb_mass_and_inertia_from_pybullet():
    """size scales the block's geometry: pybullet's AABB of the loaded body is the URDF's
    0.13 x 0.06 x 0.03 m box times the scale (sorted: the grasp turns it thin along palm
    x); the mass is kept (mass is its own parameter) and the inertia scales with s^2 (a
    box of fixed mass: m (b^2 + c^2) / 12). The initial grasp places the fingers on the
    scaled block: a 0.6 s hold with a 3 N pull keeps it (held or slid, not dropped)."""
    import numpy as np
    import pybullet as p

    from dexhand.tasks.report import task_simulation

    def measure(size):
        sim = task_simulation("block", 0, size=size)
        try:
            lo, hi = p.getAABB(sim.object_id, -1, physicsClientId=sim.world.client)
            info = p.getDynamicsInfo(sim.object_id, -1, physicsClientId=sim.world.client)
            m, inertia = info[0], info[2]
            return np.sort(np.subtract(hi, lo)), m, np.asarray(inertia)
        finally:
            sim.close()

    box = np.sort([0.13, 0.06, 0.03])  # urdf/objects/block.urdf
    ext0, m0, i0 = measure(None)
    assert ext0 == pytest.approx(box, abs=1e-6)
    for s in (0.8, 1.2):
        ext, m, inertia = measure(s)
        assert ext == pytest.approx(s * box, abs=1e-6)
        assert m == pytest.approx(m0) and inertia == pytest.approx(s * s * i0)
    spec = get_task("hold")
    base = dict(spec.defaults(), **HOLD_FIXED, pull_force=3.0, seed=4)
    ref = without_timing(spec.summary(**base))
    for s in (0.8, 1.2):
        d = without_timing(spec.summary(**dict(base, size=s)))
        assert d["size"] == s and d["outcome"] != "dropped", (s, d["outcome"], d["missed"])
        assert {k for k in d if d[k] != ref[k]} - {"size"}, s  # the run changed, not only the echo
    with pytest.raises(ValueError, match="size scale"):
        task_simulation("block", 0, size=0.0)


def test_sweep_over_size_reruns_bit_for_bit(ray_two_workers, tmp_path):
    space = ["size=0.8:1.2", "friction=0.3:1.0"]
    fixed = dict(HOLD_FIXED, pull_force=2.0)
    table = sweep.run("hold", space, trials=4, seed=3, fixed=fixed, workers=2,
                      out=tmp_path / "size.csv")
    assert set(table.column("status").to_pylist()) == {"ok"}, table.column("error").to_pylist()
    rows = table.to_pylist()
    assert all(0.8 <= r["param_size"] < 1.2 and r["size"] == r["param_size"] for r in rows)
    again = sweep.run("hold", space, trials=4, seed=3, fixed=fixed, workers=2)
    assert comparable(again) == comparable(table)
    row = rows[2]
    words = shlex.split(row["command"])
    assert "--size" in words
    js = tmp_path / "alone.json"
    subprocess.run([DEXHAND, *words[1:], "--json", str(js)], check=False, capture_output=True,
                   timeout=600)
    alone = without_timing(json.loads(js.read_text()))
    assert alone == {k: row[k] for k in alone}
