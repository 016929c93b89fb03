"""The Foxglove 3D scene of a pull recording, checked with Foxglove's own schemas from PyPI
(foxglove-schemas-protobuf), not the project's copy:

- the schema in the file for each scene topic describes the same message as the package's
  class (every field: name, number, type, label, message type, recursively);
- every message decodes with the package's class and carries no field unknown to it;
- every frame id a scene entity uses has a transform path to the root `world` at the entity's
  timestamp, the transforms form a tree;
- timestamps (log times, and the messages' own) increase, and equal each other;
- the object's frame is where /rig/carriage says, within 1 um, and the scene is planar.

Usage: python check_foxglove_scene.py RECORDING.mcap
"""

import math
import sys

from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from mcap.reader import make_reader
import json

from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
from foxglove_schemas_protobuf.SceneUpdate_pb2 import SceneUpdate

TOPICS = {
    "/rig/transforms": FrameTransforms,
    "/rig/scene": SceneUpdate,
    "/rig/scene/contacts": SceneUpdate,
}


def repeated(f):
    """Whether field `f` is repeated (protobuf 7 dropped `label`)."""
    return f.is_repeated if hasattr(f, "is_repeated") else f.label == f.LABEL_REPEATED


def fields(desc, seen=None):
    """A message descriptor's fields, recursively: (path, number, type, repeated)."""
    seen = set() if seen is None else seen
    if desc.full_name in seen:
        return []
    seen.add(desc.full_name)
    out = []
    for f in desc.fields:
        kind = f.message_type.full_name if f.message_type else f.type
        out.append((f"{desc.full_name}.{f.name}", f.number, kind, repeated(f)))
        if f.message_type:
            out.extend(fields(f.message_type, seen))
    return sorted(out)


def file_descriptor(schema):
    """The message descriptor of `schema` (a protobuf FileDescriptorSet) as the file has it."""
    fds = descriptor_pb2.FileDescriptorSet.FromString(schema.data)
    pool = descriptor_pool.DescriptorPool()
    for fd in fds.file:
        pool.Add(fd)
    return pool.FindMessageTypeByName(schema.name)


def no_unknown_fields(msg, where):
    """Every field of `msg` (recursively) is one the package's class knows."""
    try:
        from google.protobuf import unknown_fields

        assert len(unknown_fields.UnknownFieldSet(msg)) == 0, f"{where}: unknown fields"
    except ImportError:
        assert not msg.UnknownFields(), f"{where}: unknown fields"
    for f, v in msg.ListFields():
        if f.message_type is None:
            continue
        for m in v if repeated(f) else [v]:
            no_unknown_fields(m, f"{where}.{f.name}")


def ns(ts):
    return ts.seconds * 1_000_000_000 + ts.nanos


def read(path):
    msgs = {t: [] for t in TOPICS}
    carriage = []
    with open(path, "rb") as f:
        reader = make_reader(f)
        for schema, channel, message in reader.iter_messages():
            if channel.topic == "/rig/carriage":
                carriage.append((message.log_time, json.loads(message.data)))
            if channel.topic not in TOPICS:
                continue
            cls = TOPICS[channel.topic]
            assert channel.message_encoding == "protobuf", channel
            assert schema.encoding == "protobuf" and schema.name == cls.DESCRIPTOR.full_name, schema
            if not msgs[channel.topic]:
                ours, theirs = fields(file_descriptor(schema)), fields(cls.DESCRIPTOR)
                assert ours == theirs, f"{schema.name}: the file's schema is not Foxglove's"
            m = cls.FromString(message.data)
            no_unknown_fields(m, channel.topic)
            msgs[channel.topic].append((message.log_time, m))
    return msgs, carriage


def check_times(msgs):
    for topic, ms in msgs.items():
        assert ms, f"{topic}: no message"
        logs = [t for t, _ in ms]
        assert all(b > a for a, b in zip(logs, logs[1:])), f"{topic}: log times do not increase"
        for log, m in ms:
            stamps = [ns(t.timestamp) for t in getattr(m, "transforms", [])]
            stamps += [ns(e.timestamp) for e in getattr(m, "entities", [])]
            assert stamps and all(s == log for s in stamps), f"{topic}: timestamps off the log time"


def check_frames(msgs):
    """Every entity's frame reaches `world` through the transforms known at its timestamp."""
    parents, history, k = {}, msgs["/rig/transforms"], 0
    updates = msgs["/rig/scene"] + msgs["/rig/scene/contacts"]
    entities = sorted(((ns(e.timestamp), e) for _, u in updates for e in u.entities), key=lambda p: p[0])
    for when, e in entities:
        while k < len(history) and history[k][0] <= when:
            for t in history[k][1].transforms:
                old = parents.setdefault(t.child_frame_id, t.parent_frame_id)
                assert old == t.parent_frame_id, f"{t.child_frame_id} has two parents"
                q = t.rotation
                assert abs(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w - 1) < 1e-6, t
                assert t.translation.z == 0 and q.x == 0 and q.y == 0, f"not planar: {t}"
            k += 1
        frame, path = e.frame_id, [e.frame_id]
        while frame != "world":
            assert frame in parents, f"entity {e.id}: no transform path from {path} to world"
            frame = parents[frame]
            path.append(frame)
            assert len(path) < 20, f"a cycle: {path}"
    return sorted(parents), len(entities)


def check_object(msgs, carriage):
    """The object's and the carriage's frames against /rig/carriage (mm), within 1 um."""
    by_time = dict(carriage)
    worst = 0.0
    for log, m in msgs["/rig/transforms"]:
        c = by_time[log]
        tf = {t.child_frame_id: t for t in m.transforms}
        for frame, key in [("object", "object"), ("carriage", "carriage")]:
            t = tf[frame]
            assert t.parent_frame_id == "world", t
            d = math.hypot(t.translation.x * 1e3 - c[f"{key}_x_mm"], t.translation.y * 1e3 - c[f"{key}_y_mm"])
            worst = max(worst, d)
            assert d <= 1e-3, f"{frame} at {log} ns: {d * 1e3:.3f} um from /rig/carriage"
    assert len(msgs["/rig/transforms"]) == len(carriage), "a transform set per carriage sample"
    return worst


def main(path, one_finger=False):
    msgs, carriage = read(path)
    check_times(msgs)
    frames, entities = check_frames(msgs)
    worst = check_object(msgs, carriage)
    assert len(msgs["/rig/scene"]) == 1, "the fixed geometry once"
    ids = sorted(e.id for e in msgs["/rig/scene"][0][1].entities)
    expected = {"palm", "object", "carriage", "phalanx_R1"} | (set() if one_finger else {"phalanx_L1"})
    assert expected <= set(ids), ids
    assert one_finger != ("phalanx_L1" in ids), f"one finger: {one_finger}, entities {ids}"
    counts = {t: len(ms) for t, ms in msgs.items()}
    print(f"foxglove scene: {counts} decoded with foxglove-schemas-protobuf; frames {frames};")
    print(f"  {entities} entities reach world; the object within {worst * 1e3:.2e} um of /rig/carriage")


if __name__ == "__main__":
    # FILE [--one-finger]: the one-finger set-up's recording has the right finger only.
    main(sys.argv[1], "--one-finger" in sys.argv[2:])
