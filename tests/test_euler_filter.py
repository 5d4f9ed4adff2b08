"""kfanim.euler_filter: angle keys made continuous without changing any key's rotation.

Oracles: scipy's ``Rotation.from_euler`` for "the same rotation", and a brute-force search over
both angle triples of each rotation and whole turns of each angle for "the nearest".
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import kfanim as kf
from kfanim.rotations import _equivalent_angles

ANGLES = st.floats(-40.0, 40.0)  # radians: several turns either way
KEYS = st.lists(st.tuples(ANGLES, ANGLES, ANGLES), min_size=1, max_size=10)


def nearest_by_search(key, before, order):
    """The smallest squared distance to ``before`` over both triples of ``key``'s rotation and
    every angle moved by -3..3 turns around its nearest."""
    best = np.inf
    for triple in (key, _equivalent_angles(key, order)):
        base = triple + 2 * np.pi * np.round((before - triple) / (2 * np.pi))
        for shifts in itertools.product(range(-3, 4), repeat=3):
            best = min(best, float(np.sum((base + 2 * np.pi * np.array(shifts) - before) ** 2)))
    return best


@settings(max_examples=80, deadline=None)
@given(KEYS, st.sampled_from(kf.AXIS_ORDERS))
def test_every_key_keeps_its_rotation_and_is_the_nearest_triple_to_the_one_before(keys, order):
    keys = np.array(keys)
    filtered = kf.euler_filter(keys, order)
    assert filtered.shape == keys.shape
    np.testing.assert_array_equal(filtered[0], keys[0])
    # the same rotations, as Euler angles (scipy: intrinsic = upper case) and as fixed angles
    expected = Rotation.from_euler(order.upper(), keys).as_matrix()
    np.testing.assert_allclose(kf.euler_angles(filtered, order), expected, atol=1e-9)
    fixed = Rotation.from_euler(order, keys).as_matrix()  # extrinsic: lower case
    np.testing.assert_allclose(kf.fixed_angles(filtered, order), fixed, atol=1e-9)
    for i in range(1, len(keys)):
        step = float(np.sum((filtered[i] - filtered[i - 1]) ** 2))
        assert step <= nearest_by_search(keys[i], filtered[i - 1], order) + 1e-9
    np.testing.assert_allclose(kf.euler_filter(filtered, order), filtered, atol=1e-9)


def test_a_yaw_that_wraps_past_180_degrees_keeps_going():
    keys = np.radians([[160.0, 10.0, 0.0], [175.0, 10.0, 0.0], [-170.0, 10.0, 0.0]])
    filtered = np.degrees(kf.euler_filter(keys, "yxz"))
    np.testing.assert_allclose(filtered[:, 0], [160.0, 175.0, 190.0])


@pytest.mark.parametrize("order", ["yxz", "zyx", "zxz"])
def test_angles_read_back_from_a_smooth_turn_through_the_flip_are_the_turn_again(order):
    """A turn whose middle angle passes the range ``angles_from_matrix`` returns (90 degrees for
    Tait-Bryan orders, 0 for proper Euler ones) comes back flipped; the filter undoes it."""
    tait = order in kf.TAIT_BRYAN_ORDERS
    middle = np.linspace(65.0, 125.0, 7) if tait else np.linspace(55.0, -65.0, 7)  # no key at lock
    true = np.radians(np.column_stack([np.linspace(150, 210, 7), middle, np.linspace(0, 30, 7)]))
    read = kf.euler_angles_from_matrix(kf.euler_angles(true, order), order)
    assert np.max(np.abs(np.diff(read, axis=0))) > np.radians(90.0)  # the jump is there
    np.testing.assert_allclose(kf.euler_filter(read, order), true, atol=1e-9)


@pytest.mark.parametrize(
    ("angles", "order", "message"),
    [
        ([0.1, 0.2, 0.3], "yxz", "shape \\(n, 3\\)"),
        ([[0.1, 0.2, 0.3, 0.4]], "yxz", "shape"),
        ([[0.1, np.nan, 0.3]], "yxz", "finite|NaN"),
        ([[0.1, 0.2, 0.3]], "xxy", "order"),
    ],
)
def test_bad_keys_or_orders_get_a_clear_error(angles, order, message):
    with pytest.raises(ValueError, match=message):
        kf.euler_filter(angles, order)
