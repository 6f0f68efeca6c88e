"""Shared fixtures: the bundled hand in dexhand and, independently, in pybullet."""

from __future__ import annotations

import itertools
import os

import numpy as np
import pytest

import dexhand


@pytest.fixture(scope="session")
def hand() -> dexhand.HandModel:
    return dexhand.utah_mit_hand()


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)


# One block of 64 UDP ports per pytest process, [10000 + 64 (pid % 800), +64): several
# worktrees' suites run at once on this machine, and on Linux a socket bound to a port
# receives every joined group's datagrams on it, so the port alone must differ. Blocks of
# 4 at 7700 + 4 (pid % 50) overlapped for pids 1-3 apart (a daemon test then read another
# suite's IDLE status).
_lcm_ports = itertools.count(10000 + 64 * (os.getpid() % 800))


def lcm_test_url() -> str:
    """A loopback LCM URL (ttl=0) on a port no other test of this process uses."""
    port = next(_lcm_ports)
    return f"udpm://239.255.76.67:{port}?ttl=0"


def random_postures(hand: dexhand.HandModel, rng: np.random.Generator, n: int) -> np.ndarray:
    lower, upper = hand.joint_limits()
    return lower + rng.random((n, hand.num_joints)) * (upper - lower)


# Long end-to-end tests: processes over LCM on the wall clock (the daemon, the simulator
# as hardware), tasks that simulate seconds, and the URDF check. `pytest -m "not slow"`
# runs the fast set (README). Marked here, in one place, by module or test name.
SLOW_MODULES = {"test_daemon.py", "test_sim_lcm.py", "test_tasks_hold.py", "test_tasks_pinch.py",
                "test_tasks_twiddle.py", "test_tasks_twiddle_roles.py", "test_tasks_manipulate.py",
                "test_controller_hybrid.py"}
SLOW_TESTS = {"test_check_urdf_passes", "test_plot_writes_a_png_and_analyse_counts"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.name in SLOW_MODULES or item.originalname in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)
