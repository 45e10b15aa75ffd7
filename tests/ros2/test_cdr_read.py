"""The loops read odometry and cmd_vel straight from CDR bytes: the fields come out as
the Cyclone DDS binding serialised them, in either byte order and in XCDR1 and XCDR2, and
bytes that are not such a message are refused, never trusted."""

from __future__ import annotations

import numpy as np
import pytest
from cyclonedds.idl._support import Endianness
from hypothesis import given, settings
from hypothesis import strategies as st

from skysim.ros2 import dds_types as t
from skysim.ros2.cdr_read import MalformedSample, decode_odometries, decode_twist_linear

ENCODINGS = [(endian, v2) for endian in (Endianness.Little, Endianness.Big)
             for v2 in (False, True)]
finite = st.floats(-1e6, 1e6, allow_nan=False)
frame = st.text(st.characters(codec="ascii", exclude_characters="\0"), min_size=0,
                max_size=12)


def odometry(frame_id: str, child: str, position, orientation, linear) -> t.Odometry_:
    message = t.Odometry_(header=t.Header_(t.Time_(7, 9), frame_id), child_frame_id=child)
    message.pose.pose = t.Pose_(position=t.Point_(*position),
                                orientation=t.Quaternion_(*orientation))
    message.pose.covariance = list(np.arange(36.0))  # numbers that must not be read
    message.twist.twist = t.Twist_(linear=t.Vector3_(*linear),
                                   angular=t.Vector3_(-1.0, -2.0, -3.0))
    return message


def decoded(data: bytes) -> tuple[tuple[float, ...], ...] | None:
    """(position, orientation, linear) of one sample as the loop reads it, None if refused."""
    positions, orientations, linear, ok = decode_odometries([data])
    if not ok[0]:
        assert np.isnan(positions[0]).all()
        return None
    return tuple(positions[0]), tuple(orientations[0]), tuple(linear[0])


@pytest.mark.parametrize(("endian", "v2"), ENCODINGS)
@settings(max_examples=40, deadline=None)
@given(frame_id=frame, child=frame, position=st.tuples(finite, finite, finite),
       orientation=st.tuples(finite, finite, finite, finite),
       linear=st.tuples(finite, finite, finite))
def test_odometry_fields_come_out_as_the_binding_serialised_them(endian, v2, frame_id, child,
                                                                  position, orientation,
                                                                  linear):
    data = odometry(frame_id, child, position, orientation, linear).serialize(
        endianness=endian, use_version_2=v2)
    assert decoded(data) == (position, orientation, linear)


@pytest.mark.parametrize(("endian", "v2"), ENCODINGS)
def test_twist_linear_comes_out_as_the_binding_serialised_it(endian, v2):
    twist = t.Twist_(linear=t.Vector3_(0.25, -1.5, 3e-3), angular=t.Vector3_(9.0, 9.0, 9.0))
    data = twist.serialize(endianness=endian, use_version_2=v2)
    assert decode_twist_linear(data) == (0.25, -1.5, 3e-3)


def test_bytes_that_are_not_the_message_are_refused():
    good = odometry("world", "cf0/base_link", (1, 2, 3), (0, 0, 0, 1), (4, 5, 6)).serialize(
        use_version_2=False)
    bads = (b"", b"\x00", b"\x00\x0a\x00\x00" + good[4:], good[:60], good[:-100],
            good[:12] + b"\xff\xff\xff\x7f" + good[16:])
    for bad in bads:
        assert decoded(bad) is None
    *_, ok = decode_odometries([good, *bads, good])
    assert ok.tolist() == [True] + [False] * len(bads) + [True]
    with pytest.raises(MalformedSample):
        decode_twist_linear(good[:20])


def test_many_odometries_at_once_equal_each_alone_and_skip_the_malformed():
    rng = np.random.default_rng(2)
    samples, values = [], []
    for k in range(12):
        frame_id, child = "world" if k % 3 else "map", f"cf{k}/base_link"
        values.append(rng.normal(size=10).tolist())
        v = values[-1]
        samples.append(odometry(frame_id, child, v[:3], v[3:7], v[7:]).serialize(
            endianness=Endianness.Big if k % 4 == 0 else Endianness.Little,
            use_version_2=k % 5 == 0))
    samples[7] = samples[7][:100]
    positions, orientations, linear, ok = decode_odometries(samples)
    assert ok.tolist() == [k != 7 for k in range(12)]
    assert np.isnan(positions[7]).all()
    for k in np.flatnonzero(ok):
        row = (tuple(positions[k]), tuple(orientations[k]), tuple(linear[k]))
        assert row == decoded(samples[k])
        assert row == (tuple(values[k][:3]), tuple(values[k][3:7]), tuple(values[k][7:]))
