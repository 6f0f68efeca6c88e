"""The simulator's parameter tables (cpp/include/dexhand/sim/sim_parameters.hpp, read in Python
as dexhand.sim.actuator_parameters() and sensor_parameters()) against the three places that
take those numbers: the dataclasses ActuatorParams and SensorParams (their fields and their
check()), and the binding (the dicts SimulatedHand takes). Expected values: each row's own
range, probed at values on both sides of every bound; each of the three must refuse exactly
the values the row refuses, with a message naming the struct and the field.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import dexhand
from dexhand.sim import ActuatorParams, SensorParams, SimulatedHand, actuator_parameters, sensor_parameters

PROBES = [-math.inf, -1.0, -1e-300, 0.0, 1e-300, 0.005, 1.0, 5000.0, 1e300, math.inf, math.nan]
TABLES = [("ActuatorParams", ActuatorParams, actuator_parameters),
          ("SensorParams", SensorParams, sensor_parameters)]


def _row_accepts(row: dict, v: float) -> bool:
    return v >= row["lo"] and (v <= row["hi"] if row["hi_closed"] else v < row["hi"])


@pytest.fixture(scope="module")
def hand():
    return dexhand.utah_mit_hand()


def _plant(hand, actuators: ActuatorParams, sensors: SensorParams) -> SimulatedHand:
    # The same dicts Simulation passes (python/dexhand/sim/simulation.py).
    act = {f.name: getattr(actuators, f.name) for f in dataclasses.fields(actuators) if f.name != "friction_model"}
    return SimulatedHand(hand, dt=1e-3, has_object=True, record_contacts=False, explicit_friction=True,
                         actuators=act, sensors=dict(vars(sensors)),
                         joint_bias=np.zeros(16), tension_bias=np.zeros(32))


@pytest.mark.parametrize("struct_name, cls, table", TABLES)
def test_every_dataclass_field_has_one_row(struct_name, cls, table):
    rows = table()
    names = [r["name"] for r in rows]
    assert len(names) == len(set(names))
    numeric = [f.name for f in dataclasses.fields(cls) if f.name != "friction_model"]
    assert names == numeric  # same fields, same order as the C++ struct's declaration
    for r in rows:
        assert r["doc"] and r["unit"] and r["range"]
        assert _row_accepts(r, getattr(cls(), r["name"])), f"{r['name']}: default out of range"


@pytest.mark.parametrize("struct_name, cls, table", TABLES)
def test_check_and_the_binding_refuse_what_the_row_refuses(hand, struct_name, cls, table):
    for row in table():
        for v in PROBES:
            params = cls(**{row["name"]: v})
            others = (ActuatorParams(), SensorParams())
            args = (params, others[1]) if cls is ActuatorParams else (others[0], params)
            if _row_accepts(row, v):
                params.check()
                _plant(hand, *args)
            else:
                msg = rf"{struct_name}\.{row['name']} must be in "
                with pytest.raises(ValueError, match=msg):
                    params.check()
                with pytest.raises(ValueError, match=msg):
                    _plant(hand, *args)


def test_the_tables_keep_the_rules_the_checks_had():
    # Before the tables: actuators v >= 0 (inf allowed: max_rate = inf is no slew limit),
    # sensors finite and >= 0 (issue 5's check()s).
    for row in actuator_parameters():
        assert [_row_accepts(row, v) for v in PROBES] == [not (v < 0) and not math.isnan(v) for v in PROBES]
    for row in sensor_parameters():
        assert [_row_accepts(row, v) for v in PROBES] == [v >= 0 and math.isfinite(v) for v in PROBES]
