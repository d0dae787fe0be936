#!/usr/bin/env python3
"""Reads a rilo trajectory log knowing only TFRecord framing and proto/rilo/trajectory.proto.

Nothing of rilo's own code is used: the framing and CRC32C are implemented here from their
public definitions, and the messages come from protoc's Python output for our .proto file.
Prints the same summary figures `rilo log stat` prints, so the test can compare them.

usage: independent_reader.py PROTO_DIR LOG_FILE
       independent_reader.py --events PROTO_DIR EVENTS_FILE   (a TensorBoard event file)
"""
import importlib
import os
import struct
import subprocess
import sys
import tempfile


def crc32c_table():
    table = []
    for i in range(256):
        crc = i
        for _ in range(8):
            crc = (crc >> 1) ^ 0x82F63B78 if crc & 1 else crc >> 1
        table.append(crc)
    return table


TABLE = crc32c_table()


def crc32c(data):
    crc = 0xFFFFFFFF
    for b in data:
        crc = (crc >> 8) ^ TABLE[(crc ^ b) & 0xFF]
    return crc ^ 0xFFFFFFFF


def masked(crc):
    return (((crc >> 15) | (crc << 17)) + 0xA282EAD8) & 0xFFFFFFFF


def records(path):
    with open(path, "rb") as f:
        data = f.read()
    pos = 0
    while pos < len(data):
        header = data[pos:pos + 12]
        if len(header) < 12:
            raise ValueError(f"truncated header at {pos}")
        (length,) = struct.unpack("<Q", header[:8])
        (length_crc,) = struct.unpack("<I", header[8:])
        if masked(crc32c(header[:8])) != length_crc:
            raise ValueError(f"bad length crc at {pos}")
        payload = data[pos + 12:pos + 12 + length]
        (payload_crc,) = struct.unpack("<I", data[pos + 12 + length:pos + 16 + length])
        if masked(crc32c(payload)) != payload_crc:
            raise ValueError(f"bad payload crc at {pos}")
        yield payload
        pos += 16 + length


def compile_proto(proto_dir, name, imports=()):
    out_dir = tempfile.mkdtemp()
    files = [os.path.join(proto_dir, *f.split("/")) for f in (*imports, name)]
    subprocess.run(["protoc", f"--python_out={out_dir}", "-I", proto_dir, *files], check=True)
    sys.path.insert(0, out_dir)
    return importlib.import_module(name.replace("/", ".").replace(".proto", "_pb2"))


def read_events(proto_dir, events_file):
    """TensorBoard event file: prints the event count, the scalar tags and the steps."""
    pb = compile_proto(proto_dir, "tensorboard/event.proto")
    events = 0
    tags = set()
    steps = []
    for i, payload in enumerate(records(events_file)):
        e = pb.Event()
        e.ParseFromString(payload)
        if i == 0:
            assert e.file_version == "brain.Event:2", "first event must name the file version"
        else:
            assert e.WhichOneof("what") == "summary"
            tags.update(v.tag for v in e.summary.value)
            steps.append(e.step)
        events += 1
    print(f"events {events}")
    print("steps " + " ".join(str(s) for s in steps))
    print("tags " + " ".join(sorted(tags)))


def main():
    if sys.argv[1] == "--events":
        read_events(sys.argv[2], sys.argv[3])
        return
    proto_dir, log_file = sys.argv[1], sys.argv[2]
    pb = compile_proto(proto_dir, "rilo/trajectory.proto", ["rilo/doom_settings.proto"])

    it = records(log_file)
    first = pb.LogRecord()
    first.ParseFromString(next(it))
    assert first.WhichOneof("body") == "header", "first record is not a header"
    h = first.header
    count = goals = actions = success_actions = 0
    for payload in it:
        rec = pb.LogRecord()
        rec.ParseFromString(payload)
        assert rec.WhichOneof("body") == "trajectory"
        t = rec.trajectory
        assert len(t.actions) == 0, "demo trajectories hold states only"
        assert len(t.layout.cells) == t.layout.width * t.layout.height
        count += 1
        n = len(t.positions) - 1
        actions += n
        if t.outcome == pb.OUTCOME_GOAL:
            goals += 1
            success_actions += n
    print(f"env {h.env}")
    print(f"move_style {h.move_style}")
    print(f"trajectories {count}")
    print(f"success {goals / count:.4f}")
    print(f"mean_length {actions / count:.2f}")


if __name__ == "__main__":
    main()
