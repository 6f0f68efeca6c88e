"""`dexhand run hold|pinch|twiddle` with their own parsers (issue 14, tasks/task_cli.py):
each task's --help lists only its options, every number is checked before anything starts
(exit 2 naming the option), and a run that misses a target exits 1 with `MISSED: <target>`
(the registry's `completed` is the verdict; its `missed` the words)."""

from __future__ import annotations

import json

import pytest

from dexhand.cli import main


@pytest.mark.parametrize("task, own, foreign", [
    ("hold", "--pull", "--angle"),
    ("pinch", "--depth", "--pull"),
    ("twiddle", "--angle", "--depth"),
])
def test_each_task_lists_only_its_own_options(task, own, foreign, capsys):
    with pytest.raises(SystemExit) as e:
        main(["run", task, "--help"])
    assert e.value.code == 0
    out = capsys.readouterr().out
    assert f"dexhand run {task}" in out and own in out and foreign not in out


@pytest.mark.parametrize("argv, option", [
    (["hold", "--duration", "nan"], "--duration"),
    (["hold", "--pull", "-1"], "--pull"),
    (["hold", "--friction", "0"], "--friction"),
    (["hold", "--duration", "1e9"], "--duration"),
    (["pinch", "--depth", "-0.01"], "--depth"),
    (["pinch", "--depth", "1"], "--depth"),  # 1 m: an absurd size (the unit is m)
    (["pinch", "--period", "0"], "--period"),
    (["pinch", "--cycles", "0"], "--cycles"),
    (["twiddle", "--angle", "-30"], "--angle"),
    (["twiddle", "--angle", "inf"], "--angle"),
    (["twiddle", "--angle", "400"], "--angle"),
    (["twiddle", "--period", "-4"], "--period"),
    (["twiddle", "--seed", "-1"], "--seed"),
    # an LCM URL without ttl=0 (DESIGN.md: no packet leaves the machine): refused before
    # the daemon or the simulator starts
    (["twiddle", "--lcm", "udpm://239.255.76.67:7667"], "--lcm"),
    (["slip", "--lcm", "tcp://localhost"], "--lcm"),
    (["grasp", "--lcm", "udpm://239.255.76.67:7667"], "--lcm"),
])
def test_bad_numbers_are_refused_before_the_run(argv, option, capsys, tmp_path):
    plot = tmp_path / "never.png"
    assert main(["run", *argv, "--plot", str(plot)]) == 2
    err = capsys.readouterr().err
    assert option in err
    assert not plot.exists()  # nothing ran


def test_an_output_path_that_is_a_directory_is_refused(capsys, tmp_path):
    assert main(["run", "twiddle", "--plot", "", "--json", str(tmp_path)]) == 2
    assert "--json" in capsys.readouterr().err


@pytest.mark.parametrize("where", ["/proc/dexhand-never.png", "/proc/version"])
def test_an_output_path_that_cannot_be_written_is_refused_before_the_run(where, capsys):
    # /proc passes os.access(W_OK) for root, so only a trial write finds it (review of
    # session 9: the run used to fail at its end, after the work, with the OS error).
    assert main(["run", "twiddle", "--plot", where]) == 2
    err = capsys.readouterr().err
    assert "--plot" in err and "not writable" in err


def test_a_met_target_exits_0_and_writes_the_summary(capsys, tmp_path):
    out = tmp_path / "hold.json"
    assert main(["run", "hold", "--duration", "1.5", "--pull", "1", "--pull-start", "0.8",
                 "--pull-duration", "0.5", "--plot", "", "--json", str(out)]) == 0
    d = json.loads(out.read_text())
    assert d["task"] == "hold" and d["completed"] and d["missed"] == ""
    assert "MISSED" not in capsys.readouterr().out


def test_a_missed_target_exits_1_and_says_which(capsys, tmp_path):
    # A pull that outlasts the run is not ridden out: hold_summary's completed is False
    # (registry rule), so the run is a miss although the block is held.
    out = tmp_path / "hold.json"
    rc = main(["run", "hold", "--duration", "1.2", "--pull", "1", "--pull-start", "0.8",
               "--pull-duration", "1.0", "--plot", "", "--json", str(out)])
    stdout = capsys.readouterr().out
    d = json.loads(out.read_text())
    assert rc == 1 and d["held"] and not d["completed"]
    assert "MISSED: completed" in stdout and d["missed"].startswith("completed")
