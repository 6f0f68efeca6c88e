"""Shared fixtures: the bundled hand in dexhand and, independently, in pybullet."""

from __future__ import annotations

import numpy as np
import pytest

import dexhand


@pytest.fixture(scope="session")
def hand() -> dexhand.HandModel:
    return dexhand.utah_mit_hand()


@pytest.fixture()
def rng() -> np.random.Generator:
    return np.random.default_rng(20261213)


def random_postures(hand: dexhand.HandModel, rng: np.random.Generator, n: int) -> np.ndarray:
    lower, upper = hand.joint_limits()
    return lower + rng.random((n, hand.num_joints)) * (upper - lower)


# Long end-to-end tests: processes over LCM on the wall clock (the daemon, the simulator
# as hardware), tasks that simulate seconds, and the URDF check. `pytest -m "not slow"`
# runs the fast set (README). Marked here, in one place, by module or test name.
SLOW_MODULES = {"test_daemon.py", "test_sim_lcm.py", "test_tasks_hold.py", "test_tasks_pinch.py",
                "test_tasks_twiddle.py", "test_tasks_manipulate.py", "test_controller_hybrid.py"}
SLOW_TESTS = {"test_check_urdf_passes", "test_plot_writes_a_png_and_analyse_counts"}


def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.name in SLOW_MODULES or item.originalname in SLOW_TESTS:
            item.add_marker(pytest.mark.slow)
