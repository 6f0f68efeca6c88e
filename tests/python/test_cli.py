"""The `dexhand` command line: --help everywhere, info/demo print the hand, errors are clear."""

from __future__ import annotations

import subprocess
import sys

import pytest

from dexhand.cli import main


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "dexhand", *args], capture_output=True,
                          text=True, timeout=120)


def _commands() -> list[str]:
    """The commands `dexhand --help` lists (so a new command is covered without editing this)."""
    import re
    r = run("--help")
    assert r.returncode == 0 and r.stdout.startswith("usage: dexhand")
    block = r.stdout.split("  COMMAND\n", 1)[1].split("\noptions:")[0]
    return re.findall(r"^    (\w+) ", block, re.M)


def test_help():
    r = run("--help")
    assert r.returncode == 0 and "usage: dexhand" in r.stdout


def test_every_command_prints_its_usage(capsys):
    commands = _commands()
    assert {"info", "run", "demo", "sim", "daemon", "task", "spy", "record", "plot"} <= set(commands)
    for command in commands:
        with pytest.raises(SystemExit) as e:
            main([command, "--help"])
        out = capsys.readouterr().out
        assert e.value.code == 0, command
        assert out.startswith(f"usage: dexhand {command}"), (command, out[:80])


def test_info_prints_joints_tendons_and_tips(capsys):
    assert main(["info"]) == 0
    out = capsys.readouterr().out
    assert "16 joints, 32 tendons" in out
    assert "ring_dip" in out and "index_pip_flexor" in out
    assert out.count("tip radius") == 4


def test_bad_urdf_is_a_clear_error(tmp_path, capsys):
    assert main(["info", "--urdf", str(tmp_path / "none.urdf")]) == 2
    assert "none.urdf" in capsys.readouterr().err
