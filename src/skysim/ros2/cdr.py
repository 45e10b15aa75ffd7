"""ROS 2 CDR encoding (XCDR1, little endian, as rmw_cyclonedds / rmw_fastrtps write it).

Every message starts with the 4-byte encapsulation header ``00 01 00 00``; primitives are
aligned to their size counted from the end of that header; strings are a uint32 length
including the NUL terminator, the bytes, then NUL; sequences a uint32 count then elements.

`CdrWriter` encodes any message field by field (used for the low-rate topics). The hot
per-drone topics (Odometry, Twist: N messages per tick) are encoded in one numpy pass by
`OdometryBatch` and `TwistBatch`: each drone's message has a fixed layout, so the bytes
are a template with the numbers written in at fixed offsets.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Sequence

import numpy as np

ENCAPSULATION = b"\x00\x01\x00\x00"
IDENTITY_QUATERNION = (0.0, 0.0, 0.0, 1.0)


def stamp(t: float) -> tuple[int, int]:
    """Time t (s, >= 0) as builtin_interfaces/Time (sec, nanosec)."""
    ns = int(round(t * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


class CdrWriter:
    """Appends CDR-encoded fields; `bytes()` returns the message with its header."""

    def __init__(self) -> None:
        self.buf = bytearray(ENCAPSULATION)

    def align(self, size: int) -> None:
        self.buf += b"\x00" * ((-(len(self.buf) - 4)) % size)

    def pack(self, fmt: str, *values: float | int, size: int) -> None:
        """Align to ``size`` and append struct ``fmt`` (little endian, no padding)."""
        self.align(size)
        self.buf += struct.pack("<" + fmt, *values)

    def u8(self, value: int) -> None:
        self.buf.append(value & 0xFF)

    def i32(self, value: int) -> None:
        self.pack("i", value, size=4)

    def u32(self, value: int) -> None:
        self.pack("I", value, size=4)

    def f64(self, *values: float) -> None:
        self.pack(f"{len(values)}d", *values, size=8)

    def f32(self, *values: float) -> None:
        self.pack(f"{len(values)}f", *values, size=4)

    def string(self, text: str) -> None:
        data = text.encode("utf-8")
        self.u32(len(data) + 1)
        self.buf += data + b"\x00"

    def f64_array(self, values: np.ndarray) -> None:
        """Contiguous float64 values (fixed array or sequence body), aligned to 8 unless
        empty (an empty sequence has no element to align)."""
        if np.size(values) == 0:
            return
        self.align(8)
        self.buf += np.ascontiguousarray(values, dtype="<f8").tobytes()

    def header(self, t: float, frame_id: str) -> None:
        """std_msgs/Header: stamp at simulated time t, s; frame_id."""
        sec, nanosec = stamp(t)
        self.i32(sec)
        self.u32(nanosec)
        self.string(frame_id)

    def bytes(self) -> bytes:
        return bytes(self.buf)


def encode_string(text: str) -> bytes:
    """std_msgs/msg/String."""
    w = CdrWriter()
    w.string(text)
    return w.bytes()


def encode_float64(value: float) -> bytes:
    """std_msgs/msg/Float64."""
    w = CdrWriter()
    w.f64(value)
    return w.bytes()


def encode_bool(value: bool) -> bytes:
    """std_msgs/msg/Bool."""
    w = CdrWriter()
    w.u8(1 if value else 0)
    return w.bytes()


def encode_multiarray(values: np.ndarray, labels: Sequence[str]) -> bytes:
    """std_msgs/msg/Float64MultiArray (float values) or Int32MultiArray (integer values):
    one layout dimension per axis of ``values``, named by ``labels``, row-major."""
    values = np.asarray(values)
    if len(labels) != values.ndim:
        raise ValueError(f"{values.ndim} labels needed, got {len(labels)}")
    w = CdrWriter()
    w.u32(values.ndim)
    for axis, label in enumerate(labels):
        w.string(label)
        w.u32(values.shape[axis])
        w.u32(int(np.prod(values.shape[axis:])))
    w.u32(0)  # data_offset
    w.u32(values.size)
    if np.issubdtype(values.dtype, np.integer):
        w.buf += np.ascontiguousarray(values, dtype="<i4").tobytes()  # already 4-aligned
    else:
        w.f64_array(values)
    return w.bytes()


def encode_pose_array(t: float, frame_id: str, positions: np.ndarray) -> bytes:
    """geometry_msgs/msg/PoseArray of positions (N, 3) m, identity orientations."""
    w = CdrWriter()
    w.header(t, frame_id)
    w.u32(len(positions))
    poses = np.zeros((len(positions), 7))
    poses[:, :3] = positions
    poses[:, 6] = 1.0
    w.f64_array(poses)
    return w.bytes()


def encode_twist(linear: Sequence[float], angular: Sequence[float] = (0.0, 0.0, 0.0)) -> bytes:
    """geometry_msgs/msg/Twist, m/s and rad/s."""
    w = CdrWriter()
    w.f64(*linear, *angular)
    return w.bytes()


def encode_odometry(t: float, frame_id: str, child_frame_id: str, position: Sequence[float],
                    velocity: Sequence[float],
                    orientation: Sequence[float] = IDENTITY_QUATERNION) -> bytes:
    """nav_msgs/msg/Odometry: position m (in frame_id), orientation (x, y, z, w) and linear
    velocity m/s (in child_frame_id, as nav_msgs defines the twist); zero angular velocity
    and covariances."""
    w = CdrWriter()
    w.header(t, frame_id)
    w.string(child_frame_id)
    w.f64(*position, *orientation)
    w.f64_array(np.zeros(36))
    w.f64(*velocity, 0.0, 0.0, 0.0)
    w.f64_array(np.zeros(36))
    return w.bytes()


Layout = dict[str, tuple[object, int]]
"""Field name -> (numpy format, byte offset from the start of the message)."""


def encode_marker(w: CdrWriter, t: float, frame_id: str, ns: str, marker_id: int,
                  marker_type: int, points: np.ndarray, scale: Sequence[float],
                  color: Sequence[float]) -> None:
    """Append one visualization_msgs/msg/Marker (ADD, identity pose, no lifetime):
    points (M, 3) m in ``frame_id``; scale m; color RGBA in [0, 1]."""
    w.header(t, frame_id)
    w.string(ns)
    w.i32(marker_id)
    w.i32(marker_type)
    w.i32(0)  # action ADD
    w.f64(0.0, 0.0, 0.0, *IDENTITY_QUATERNION)
    w.f64(*scale)
    w.f32(*color)
    w.i32(0)  # lifetime: forever
    w.u32(0)
    w.u8(0)  # frame_locked
    w.u32(len(points))
    w.f64_array(points)
    w.u32(0)  # colors
    w.string("")  # texture_resource
    w.i32(0)  # texture: CompressedImage header stamp, frame_id, format, data
    w.u32(0)
    w.string("")
    w.string("")
    w.u32(0)
    w.u32(0)  # uv_coordinates
    w.string("")  # text
    w.string("")  # mesh_resource
    w.string("")  # mesh_file.filename
    w.u32(0)  # mesh_file.data
    w.u8(0)  # mesh_use_embedded_materials


class _Batch:
    """Messages of one fixed layout per drone, filled in by numpy at known offsets.

    templates: one encoded message per drone (zeros where numbers go); layout(i) gives
    the fields of drone i's message. Drones whose templates have equal length share a
    layout (same string lengths) and one structured array.
    """

    def __init__(self, templates: list[bytes], layout: Callable[[int], Layout]) -> None:
        self.n = len(templates)
        by_length: dict[int, list[int]] = {}
        for i, template in enumerate(templates):
            by_length.setdefault(len(template), []).append(i)
        self.groups: list[tuple[np.ndarray, np.ndarray]] = []
        for length, rows in by_length.items():
            fields = layout(rows[0])
            dtype = np.dtype({"names": list(fields), "formats": [f for f, _ in fields.values()],
                              "offsets": [o for _, o in fields.values()], "itemsize": length})
            records = np.zeros(len(rows), dtype)
            records.view(np.uint8).reshape(len(rows), length)[:] = np.frombuffer(
                b"".join(templates[i] for i in rows), np.uint8).reshape(len(rows), length)
            self.groups.append((np.asarray(rows), records))
        self._where = {i: (g, k) for g, (rows, _) in enumerate(self.groups)
                       for k, i in enumerate(rows.tolist())}

    def messages(self, only: Sequence[int] | None = None) -> list[bytes]:
        """The N messages in drone order, or (``only``) those of the drones listed."""
        wanted = range(self.n) if only is None else only
        datas = [(records.tobytes(), records.dtype.itemsize) for _, records in self.groups]
        out = []
        for i in wanted:
            group, k = self._where[i]
            data, size = datas[group]
            out.append(data[k * size:(k + 1) * size])
        return out


class OdometryBatch(_Batch):
    """nav_msgs/msg/Odometry for every drone of a swarm, one numpy pass per tick."""

    def __init__(self, frame_id: str, child_frame_ids: Sequence[str]) -> None:
        templates = [encode_odometry(0.0, frame_id, child, (0, 0, 0), (0, 0, 0))
                     for child in child_frame_ids]
        head = 4 + 8 + 4 + len(frame_id.encode()) + 1  # through frame_id's NUL

        def layout(i: int) -> Layout:
            pose = _pose_offset(head, len(child_frame_ids[i].encode()) + 1)
            twist = pose + 7 * 8 + 36 * 8  # past the pose and its covariance
            return {"sec": ("<i4", 4), "nanosec": ("<u4", 8), "position": (("<f8", 3), pose),
                    "orientation": (("<f8", 4), pose + 3 * 8), "velocity": (("<f8", 3), twist)}

        super().__init__(templates, layout)

    def encode(self, t: float, positions: np.ndarray, velocities: np.ndarray,
               only: Sequence[int] | None = None,
               orientations: np.ndarray | None = None) -> list[bytes]:
        """positions (N, 3) m, world; velocities (N, 3) m/s in each child (body) frame;
        orientations (N, 4) (x, y, z, w), body to world (None: identity); at time t, s ->
        N messages (or those of the drones in ``only``)."""
        sec, nanosec = stamp(t)
        for rows, records in self.groups:
            records["sec"] = sec
            records["nanosec"] = nanosec
            records["position"] = positions[rows]
            records["orientation"] = (IDENTITY_QUATERNION if orientations is None
                                      else orientations[rows])
            records["velocity"] = velocities[rows]
        return self.messages(only)


def _pose_offset(head: int, child_len_with_nul: int) -> int:
    """Byte offset (from the start of the message) of pose.pose.position.x."""
    at = head + (-(head - 4)) % 4 + 4 + child_len_with_nul  # child_frame_id length + bytes
    return at + (-(at - 4)) % 8


class TwistBatch(_Batch):
    """geometry_msgs/msg/Twist for every drone, one numpy pass per tick."""

    def __init__(self, n: int) -> None:
        super().__init__([encode_twist((0, 0, 0))] * n,
                         lambda i: {"linear": (("<f8", 3), 4)})

    def encode(self, linear: np.ndarray, only: Sequence[int] | None = None) -> list[bytes]:
        """linear (N, 3) m/s -> N messages (or those of the drones in ``only``)."""
        for rows, records in self.groups:
            records["linear"] = linear[rows]
        return self.messages(only)
