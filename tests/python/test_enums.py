"""Enums on both sides: the contact model, the pyramid kind, the grasp space are bound enums
that the Python API takes (and, for the model and the space, returns), and the strings the
API took before still name them (python/bindings/named_enum.hpp); the statuses of the force
distribution and of the exact LP are enums.

The expected values are the C++ enums themselves (each string must give the same numbers as
its enum) and the strings the C++ parsers accepted (grasp/contact.cpp's
contact_model_from_string, the bindings' old kind and space parsers).
"""

from __future__ import annotations

import numpy as np
import pytest

import dexhand
from dexhand import ContactModel, ForceStatus, PyramidKind, envelop, multi_object

N = [0.0, 0.0, 1.0]


@pytest.mark.parametrize("name, value", [
    ("frictionless", ContactModel.FRICTIONLESS), ("pcwof", ContactModel.FRICTIONLESS),
    ("hard", ContactModel.HARD), ("hard_finger", ContactModel.HARD), ("pcwf", ContactModel.HARD),
    ("soft", ContactModel.SOFT), ("soft_finger", ContactModel.SOFT),
])
def test_contact_model_string_names_the_enum_and_the_property_returns_it(name, value):
    by_name = dexhand.Contact([0, 0, 0], N, model=name, mu=0.5, mu_torsion=0.01)
    by_enum = dexhand.Contact([0, 0, 0], N, model=value, mu=0.5, mu_torsion=0.01)
    assert by_name.model == value and by_enum.model == value
    assert isinstance(by_name.model, ContactModel)
    assert by_name.size == {ContactModel.FRICTIONLESS: 1, ContactModel.HARD: 3, ContactModel.SOFT: 4}[value]
    assert dexhand.Contact([0, 0, 0], N).model == ContactModel.HARD  # the default


@pytest.mark.parametrize("name, value", [("inscribed", PyramidKind.INSCRIBED), ("inner", PyramidKind.INSCRIBED),
                                         ("circumscribed", PyramidKind.CIRCUMSCRIBED),
                                         ("outer", PyramidKind.CIRCUMSCRIBED)])
def test_pyramid_kind_string_gives_the_same_rows_as_the_enum(name, value):
    c = dexhand.Contact([0, 0, 0], N, mu=0.5)
    a, b = dexhand.pyramid_rows(c, 6, name), dexhand.pyramid_rows(c, 6, value)
    np.testing.assert_array_equal(a, b)
    # Inscribed and circumscribed differ (the face slope mu cos(pi/L) against mu), so the
    # comparison above could fail if a string were mapped to the other kind.
    other = PyramidKind.CIRCUMSCRIBED if value == PyramidKind.INSCRIBED else PyramidKind.INSCRIBED
    assert not np.array_equal(a, dexhand.pyramid_rows(c, 6, other))
    span = envelop.polyhedral_cone_span(c, 4, name)
    np.testing.assert_array_equal(span, envelop.polyhedral_cone_span(c, 4, value))


def test_grasp_space_string_and_enum_give_the_same_grasp():
    o = multi_object.GraspObject(np.zeros(3))
    f = multi_object.FingerObjectContact(0, np.array([0.0, -1.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    a = multi_object.MultiObjectGrasp("planar", [o], [f])
    b = multi_object.MultiObjectGrasp(multi_object.GraspSpace.PLANAR, [o], [f])
    assert a.space == multi_object.GraspSpace.PLANAR and b.space == multi_object.GraspSpace.PLANAR
    np.testing.assert_array_equal(a.D_L(), b.D_L())


def test_a_bad_name_is_a_value_error_listing_the_allowed_ones():
    with pytest.raises(ValueError, match=r"unknown contact model 'sticky' \(allowed: 'frictionless'.*'soft'.*ContactModel"):
        dexhand.Contact([0, 0, 0], N, model="sticky")
    c = dexhand.Contact([0, 0, 0], N)
    with pytest.raises(ValueError, match=r"unknown pyramid kind 'middle' \(allowed: 'inscribed', 'inner', "
                                         r"'circumscribed', 'outer', or a PyramidKind\)"):
        dexhand.pyramid_rows(c, 4, "middle")
    with pytest.raises(ValueError, match="unknown pyramid kind 'INSCRIBED'"):  # names are exact
        envelop.polyhedral_cone_span(c, 4, "INSCRIBED")
    with pytest.raises(ValueError, match="unknown grasp space 'curved'"):
        multi_object.MultiObjectGrasp("curved", [], [])
    with pytest.raises(TypeError):  # neither the enum nor a string
        dexhand.pyramid_rows(c, 4, 1)
    with pytest.raises(TypeError):  # another enum is not this one
        dexhand.pyramid_rows(c, 4, ContactModel.HARD)


def test_statuses_are_enums():
    # Three hard fingers at 120 degrees on a unit circle hold a 1 N load (a solved case), and
    # a NaN wrench is bad input (force_distribution.hpp).
    cs = [dexhand.Contact([np.cos(t), np.sin(t), 0.0], [-np.cos(t), -np.sin(t), 0.0], mu=0.5)
          for t in (0.0, 2 * np.pi / 3, 4 * np.pi / 3)]
    g = dexhand.Grasp(cs)
    ok = dexhand.distribute_forces(g, [0, 0, -1.0, 0, 0, 0], f_min=0.1, f_max=10.0)
    assert ok.status == ForceStatus.SOLVED and ok.feasible
    bad = dexhand.distribute_forces(g, [0, 0, np.nan, 0, 0, 0])
    assert bad.status == ForceStatus.BAD_INPUT
    assert isinstance(bad.status, ForceStatus)
    lp = envelop.exact_lp_maximize(np.array([1.0]), np.zeros((0, 1)), np.zeros(0),
                                   np.array([[1.0], [-1.0]]), np.array([2.0, 0.0]))
    assert lp.status == envelop.LpStatus.OPTIMAL and lp.value == 2.0
    unb = envelop.exact_lp_maximize(np.array([1.0]), np.zeros((0, 1)), np.zeros(0),
                                    np.array([[-1.0]]), np.array([0.0]))
    assert unb.status == envelop.LpStatus.UNBOUNDED


def test_wrench_kind_is_an_enum_on_both_sides():
    # The C++ WrenchProfile::Kind is bound as WrenchKind; the binding and the Python
    # Disturbance take the enum or the string that names it, and an unknown name is refused.
    from dexhand.sim import Disturbance, WrenchKind, WrenchProfile

    for kind, name in [(WrenchKind.STEP, "step"), (WrenchKind.RAMP, "ramp"),
                       (WrenchKind.PULSE, "pulse")]:
        a = WrenchProfile(kind, [1.0, 0, 0], [0, 0, 0], 0.1, 0.2)
        b = WrenchProfile(name, [1.0, 0, 0], [0, 0, 0], 0.1, 0.2)
        assert a.kind == kind and b.kind == kind
        assert [a.scale(t) for t in (0.0, 0.15, 0.25, 0.4)] == [b.scale(t) for t in (0.0, 0.15, 0.25, 0.4)]
        d = Disturbance((1.0, 0, 0), (0, 0, 0), 0.1, 0.2, kind)
        assert d.kind == name and d.wrench_profile().kind == kind
    with pytest.raises(ValueError, match="wrench profile kind 'jerk'"):
        WrenchProfile("jerk", [1.0, 0, 0], [0, 0, 0])


def test_comparing_an_enum_with_a_string_is_refused_not_silently_false():
    # The API accepts "soft" for ContactModel.SOFT, so `c.model == "soft"` looks
    # right and was always False; it now raises, naming the enum and how to compare.
    with pytest.raises(TypeError, match="ContactModel with the string 'soft' is never true"):
        _ = ContactModel.SOFT == "soft"
    with pytest.raises(TypeError, match="PyramidKind"):
        _ = PyramidKind.INSCRIBED != "inscribed"
    # Enum against enum (and against other types) keeps its meaning, and hashing too.
    assert ContactModel.SOFT == ContactModel.SOFT
    assert ContactModel.SOFT != ContactModel.HARD
    assert (ContactModel.SOFT == None) is False  # noqa: E711
    assert {ContactModel.SOFT: 1}[ContactModel.SOFT] == 1
    assert ContactModel.SOFT in (ContactModel.HARD, ContactModel.SOFT)
