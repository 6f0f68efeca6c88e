"""The binding reads the controller's parameter table (controller_parameters.hpp): every
property of ControllerConfig and its sections is a row, and a value just outside a row's
range is refused with ValueError naming the row, as ControllerConfig::validate() and the
daemon's YAML reader refuse it (tests/cpp/io/test_controller_parameters.cpp)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import dexhand

SECTIONS = {"": dexhand.ControllerConfig, "slip": dexhand.SlipReflexConfig,
            "contact": dexhand.ContactConfig, "estimator": dexhand.EstimatorConfig}
ROWS = dexhand.controller_parameters()


def _split(name: str) -> tuple[str, str]:
    section, _, member = name.rpartition(".")
    return section, member


def _properties(cls) -> set[str]:
    return {k for k, v in vars(cls).items() if isinstance(v, property)}


def test_every_property_is_a_row_and_every_row_a_property():
    for section, cls in SECTIONS.items():
        rows = {_split(r["name"])[1] for r in ROWS if _split(r["name"])[0] == section}
        props = _properties(cls)
        if section == "":
            props -= {"slip", "contact", "estimator"}
        assert props == rows, (section, props ^ rows)
    names = [r["name"] for r in ROWS]
    assert len(names) == len(set(names))


def _outside(row) -> list[float]:
    values = [math.nan]
    if row["type"] in ("int", "unsigned"):
        return [int(row["lo"]) - 1, int(row["hi"]) + 1]  # (NaN and fractions are not ints)
    values.append(row["lo"] if row["lo_open"] else np.nextafter(row["lo"], -np.inf))
    values.append(row["hi"] if row["hi_open"] else np.nextafter(row["hi"], np.inf))
    return values


@pytest.mark.parametrize("row", [r for r in ROWS if r["type"] != "str"], ids=lambda r: r["name"])
def test_binding_refuses_what_the_table_refuses(row):
    section, member = _split(row["name"])
    obj = SECTIONS[section]()
    default = getattr(obj, member)
    for v in _outside(row):
        value = np.full(3, v) if row["type"] == "vector3" else v
        with pytest.raises(ValueError, match=row["name"].replace(".", r"\.")):
            setattr(obj, member, value)
        np.testing.assert_array_equal(getattr(obj, member), default)  # unchanged
    # The default is inside its range and is taken back.
    setattr(obj, member, default)


def test_binding_refuses_an_empty_object_and_validate_checks_the_rules(hand):
    cfg = dexhand.ControllerConfig()
    with pytest.raises(ValueError, match="object"):
        cfg.object = ""
    cfg.ks_internal = 1000.0  # in its own range, but ks_internal * dt = 1
    with pytest.raises(ValueError, match="ks_internal"):
        cfg.validate(hand)
    cfg = dexhand.ControllerConfig()
    cfg.hybrid_force_gain = float(np.nextafter(2.0, 0.0))
    cfg.validate(hand)
    with pytest.raises(ValueError, match=r"hybrid_force_gain = 2 is out of range \(allowed: \[0, 2\)\)"):
        cfg.hybrid_force_gain = 2.0


def test_docstrings_carry_the_range_and_unit():
    doc = dexhand.ControllerConfig.kp_position.__doc__
    assert "(0, 100000] 1/s^2" in doc and "K_u" in doc


def test_the_stub_declares_every_row_with_its_range():
    # python/dexhand/_core.pyi's config block is generated from the table (its comment
    # says how); a row added without regenerating it fails here.
    from pathlib import Path
    stub = (Path(dexhand.__file__).parent / "_core.pyi").read_text()
    for row in ROWS:
        member = _split(row["name"])[1]
        assert f"    def {member}(self)" in stub, row["name"]
        assert f'"""{row["doc"]} ({row["range"]})"""' in stub, row["name"]
