"""Reading the two messages the 20 Hz loops take by the thousand, straight from CDR bytes.

The Cyclone DDS binding deserialises a sample field by field in Python: ~95 us an
Odometry and ~40 us a Twist, so the bridge's poll of 1000 drones took ~96 ms (two 50 ms
ticks) and the stand-in's ~40 ms. Taking the serialised sample (`skysim.ros2.dds`'s
``take_latest_encoded``) and reading just the fields the loop uses with numpy, one block
per message layout, takes ~3 us a message.

A sample is the 4-byte encapsulation header, then the body; alignment counts from the
body's start. Plain CDR (XCDR1: header 0x0000 big-endian, 0x0001 little-endian, what
rmw_cyclonedds_cpp speaks) aligns a field to its own size; XCDR2's plain encoding (0x0006,
0x0007) to at most 4 bytes. A sample that is truncated or in another encoding raises
`MalformedSample`, which the caller skips: bytes off the wire never crash a loop.
"""

from __future__ import annotations

import contextlib
import struct
from collections.abc import Sequence

import numpy as np

_BODY = 4
"""Bytes of the encapsulation header; alignment counts from here."""
_ENCODINGS = {0x0000: (">", 8), 0x0001: ("<", 8), 0x0006: (">", 4), 0x0007: ("<", 4)}
"""Encapsulation kind -> (struct byte order, largest alignment)."""


_ODOMETRY_NUMBERS = 7 + 36 + 6 + 36
"""float64s after the strings: pose, its covariance, twist, its covariance."""
_TWIST = 7 + 36
"""float64s from pose.pose.position.x to twist.twist.linear.x."""


class MalformedSample(ValueError):
    """A serialised sample that is not a well-formed message of the expected type."""


def decode_odometries(samples: Sequence[bytes]) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                         np.ndarray]:
    """M Odometry samples at once -> (positions (M, 3) m, orientations (M, 4) (x, y, z, w),
    twist linear (M, 3) m/s, ok (M,) bool); a malformed one is not ok (its rows NaN).

    Samples of one length, encapsulation and frame_id length are one numpy block; within
    it, those with one child_frame_id length share one layout, found by parsing one of
    them (a swarm's names take a handful of lengths)."""
    numbers = np.full((len(samples), 10), np.nan)
    alike: dict[tuple[int, bytes, bytes], list[int]] = {}
    for k, data in enumerate(samples):
        alike.setdefault((len(data), data[:4], data[12:16]), []).append(k)
    for (length, _, _), rows in alike.items():
        first = samples[rows[0]]
        try:
            order, _, child = _odometry_layout(first)
        except MalformedSample:
            for k in rows:  # a short or odd sample: each on its own
                with contextlib.suppress(MalformedSample):
                    numbers[k] = _numbers(np.frombuffer(samples[k], np.uint8)[None, :],
                                          *_odometry_layout(samples[k])[:2])
            continue
        block = np.frombuffer(b"".join([samples[k] for k in rows]), np.uint8)
        block = block.reshape(len(rows), length)
        child_lengths = block[:, child: child + 4].copy().view(order + "u4")[:, 0]
        for value in np.unique(child_lengths).tolist():
            which = child_lengths == value
            with contextlib.suppress(MalformedSample):
                _, at, _ = _odometry_layout(samples[rows[int(np.argmax(which))]])
                numbers[np.asarray(rows)[which]] = _numbers(block[which], order, at)
    ok = ~np.isnan(numbers).all(axis=1)
    return numbers[:, :3], numbers[:, 3:7], numbers[:, 7:], ok


def _numbers(block: np.ndarray, order: str, at: int) -> np.ndarray:
    """(M, 10) float64: pose (7) and twist linear (3) of samples block (M, L) uint8."""
    pose = block[:, at: at + 56].copy().view(order + "f8")
    linear = block[:, at + _TWIST * 8: at + (_TWIST + 3) * 8].copy().view(order + "f8")
    return np.hstack([pose, linear])


def _odometry_layout(data: bytes) -> tuple[str, int, int]:
    """(struct byte order, offset of pose.pose.position.x, offset of child_frame_id's
    length) of an Odometry sample, after checking it holds the whole message."""
    order, cap = _encoding(data)
    try:
        child = _aligned(_past_string(data, _BODY + 8, order, cap), 4, cap)  # past frame_id
        at = _aligned(_past_string(data, child, order, cap), 8, cap)
    except struct.error as error:
        raise MalformedSample(f"truncated Odometry ({len(data)} bytes): {error}") from None
    if len(data) < at + _ODOMETRY_NUMBERS * 8:
        raise MalformedSample(f"truncated Odometry ({len(data)} bytes)")
    return order, at, child


def decode_twist_linear(data: bytes) -> tuple[float, float, float]:
    """geometry_msgs/msg/Twist -> its linear part (3,) m/s."""
    order, cap = _encoding(data)
    at = _aligned(_BODY, 8, cap)
    if len(data) < at + 6 * 8:
        raise MalformedSample(f"truncated Twist ({len(data)} bytes)")
    return struct.unpack_from(order + "3d", data, at)


def _encoding(data: bytes) -> tuple[str, int]:
    """(byte order, largest alignment) from the encapsulation header."""
    kind = int.from_bytes(data[:2], "big") if len(data) >= _BODY else -1
    if kind not in _ENCODINGS:
        raise MalformedSample(f"unknown CDR encapsulation {data[:2].hex() or 'none'}")
    return _ENCODINGS[kind]


def _aligned(at: int, size: int, cap: int) -> int:
    """Offset ``at`` moved up to a multiple of min(size, cap) from the body's start."""
    step = min(size, cap)
    return at + (-(at - _BODY)) % step


def _past_string(data: bytes, at: int, order: str, cap: int) -> int:
    """The offset just past the CDR string (u32 length with NUL, then bytes) at ``at``."""
    at = _aligned(at, 4, cap)
    (length,) = struct.unpack_from(order + "I", data, at)
    end = at + 4 + length
    if length == 0 or end > len(data):
        raise MalformedSample(f"string of {length} bytes past the sample's {len(data)}")
    return end
