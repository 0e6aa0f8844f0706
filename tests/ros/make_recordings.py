#!/usr/bin/env python3
"""Writes ROS recordings of the bundled sample with writers that are not camimu's own.

ROS 1 bags come from rosbags' rosbag1 Writer (ROS 1 Noetic typestore), MCAP files from the `mcap`
package's Writer (profile ros2, schema encoding ros2msg, CDR from rosbags' ROS 2 Humble
typestore) and from rosbags' rosbag2 Writer with MCAP storage, db3 bags from rosbags' rosbag2
Writer with sqlite3 storage. camimu's readers are tested against these files.

  make_recordings.py --out DIR            the full sample (data/imu0.csv, data/cam0_vio_openvins.tum)
  make_recordings.py --small --out DIR    the tiny committed fixtures (tests/data/ros/recordings/)

Times are integer nanoseconds throughout: the TUM file's 9-decimal seconds are converted with
Decimal, never float. Every message's receive (log) time is its header stamp + 3 ms on /imu0 and
+ 7 ms on the pose topics, so a test can tell the two apart. The output is byte-identical for the
same inputs and the same pinned package versions (make_recordings.sh).
"""
import argparse
import hashlib
import shutil
import sqlite3
import sys
import tempfile
from decimal import Decimal
from pathlib import Path

import numpy as np
from mcap.writer import CompressionType, Writer as McapWriter
from rosbags.rosbag1 import Writer as Bag1Writer
from rosbags.rosbag2 import StoragePlugin, Writer as Bag2Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

ROOT = Path(__file__).resolve().parents[2]
IMU_RECEIVE_DELAY_NS = 3_000_000
POSE_RECEIVE_DELAY_NS = 7_000_000

# Fixed frames of the /tf topic: world->base is some pose other than the camera's; every 10th
# pose also gets a TFMessage holding only base->other_frame, so a reader must pick the frame pair.
WORLD_BASE = ((0.125, -0.25, 0.5), (0.0, 0.0, 0.6, 0.8))
BASE_OTHER = ((0.0, 0.0, 0.0625), (0.0, 0.0, 0.0, 1.0))

TOPICS = [  # topic, ROS 2 type name (rosbags normalizes ROS 1 names to the same form)
    ('/imu0', 'sensor_msgs/msg/Imu'),
    ('/cam0/pose', 'geometry_msgs/msg/PoseStamped'),
    ('/cam0/pose_cov', 'geometry_msgs/msg/PoseWithCovarianceStamped'),
    ('/cam0/transform', 'geometry_msgs/msg/TransformStamped'),
    ('/cam0/odom', 'nav_msgs/msg/Odometry'),
    ('/tf', 'tf2_msgs/msg/TFMessage'),
]

# The small fixtures: hand-chosen values, written into the README's table as well.
SMALL_IMU = [  # stamp ns, angular velocity rad/s, linear acceleration m/s^2
    (1700000000_100000000, (0.5, -0.25, 0.125), (9.75, 0.5, -0.25)),
    (1700000000_105000000, (1.5, -1.25, 1.125), (9.5, 1.0, -0.5)),
    (1700000000_110000000, (2.5, -2.25, 2.125), (9.25, 1.5, -0.75)),
]
SMALL_POSES = [  # stamp ns, position, quaternion xyzw (T_world_cam0)
    (1700000000_102000000, (1.0, 2.0, 3.0), (0.0, 0.0, 0.0, 1.0)),
    (1700000000_152000000, (1.25, 2.25, 3.25), (0.0, 0.0, 0.6, 0.8)),
    (1700000000_202000000, (1.5, 2.5, 3.5), (0.6, 0.0, 0.0, 0.8)),
]


def seconds_text_to_ns(text):
    """'1403715289.112139940' -> 1403715289112139940, exactly."""
    ns = Decimal(text) * 1_000_000_000
    if ns != ns.to_integral_value():
        raise ValueError(f'{text}: more than 9 decimals')
    return int(ns)


def read_sample():
    imu = []
    with open(ROOT / 'data' / 'imu0.csv', encoding='ascii') as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            cols = line.strip().split(',')
            vals = [float(c) for c in cols[1:7]]
            imu.append((int(cols[0]), tuple(vals[0:3]), tuple(vals[3:6])))
    poses = []
    with open(ROOT / 'data' / 'cam0_vio_openvins.tum', encoding='ascii') as f:
        for line in f:
            if line.startswith('#') or not line.strip():
                continue
            cols = line.split()
            vals = [float(c) for c in cols[1:8]]
            poses.append((seconds_text_to_ns(cols[0]), tuple(vals[0:3]), tuple(vals[3:7])))
    return imu, poses


class Builder:
    """Message objects of one typestore (ROS 1 headers carry seq, ROS 2 ones do not)."""

    def __init__(self, store):
        self.ts = get_typestore(store)
        if 'tf2_msgs/msg/TFMessage' not in self.ts.types:  # the Noetic store lacks tf2_msgs
            self.ts.register(get_types_from_msg('geometry_msgs/TransformStamped[] transforms',
                                                'tf2_msgs/msg/TFMessage'))
        self.ros1 = store == Stores.ROS1_NOETIC
        self.t = self.ts.types

    def header(self, stamp_ns, frame_id, seq):
        stamp = self.t['builtin_interfaces/msg/Time'](sec=stamp_ns // 1_000_000_000,
                                                      nanosec=stamp_ns % 1_000_000_000)
        if self.ros1:
            return self.t['std_msgs/msg/Header'](seq=seq, stamp=stamp, frame_id=frame_id)
        return self.t['std_msgs/msg/Header'](stamp=stamp, frame_id=frame_id)

    def vec3(self, v):
        return self.t['geometry_msgs/msg/Vector3'](x=v[0], y=v[1], z=v[2])

    def quat(self, q):
        return self.t['geometry_msgs/msg/Quaternion'](x=q[0], y=q[1], z=q[2], w=q[3])

    def pose(self, p, q):
        point = self.t['geometry_msgs/msg/Point'](x=p[0], y=p[1], z=p[2])
        return self.t['geometry_msgs/msg/Pose'](position=point, orientation=self.quat(q))

    def transform_stamped(self, stamp_ns, parent, child, p, q, seq):
        tf = self.t['geometry_msgs/msg/Transform'](translation=self.vec3(p), rotation=self.quat(q))
        return self.t['geometry_msgs/msg/TransformStamped'](
            header=self.header(stamp_ns, parent, seq), child_frame_id=child, transform=tf)

    def imu(self, stamp_ns, w, a, seq):
        no_orientation = np.zeros(9, dtype=np.float64)
        no_orientation[0] = -1.0  # ROS: orientation_covariance[0] = -1 means "no orientation"
        return self.t['sensor_msgs/msg/Imu'](
            header=self.header(stamp_ns, 'imu0', seq), orientation=self.quat((0.0, 0.0, 0.0, 1.0)),
            orientation_covariance=no_orientation, angular_velocity=self.vec3(w),
            angular_velocity_covariance=np.zeros(9, dtype=np.float64),
            linear_acceleration=self.vec3(a),
            linear_acceleration_covariance=np.zeros(9, dtype=np.float64))

    def pose_messages(self, stamp_ns, p, q, seq, with_other):
        """(topic, message) of every pose topic for one camera pose."""
        t = self.t
        out = [
            ('/cam0/pose', t['geometry_msgs/msg/PoseStamped'](
                header=self.header(stamp_ns, 'world', seq), pose=self.pose(p, q))),
            ('/cam0/pose_cov', t['geometry_msgs/msg/PoseWithCovarianceStamped'](
                header=self.header(stamp_ns, 'world', seq),
                pose=t['geometry_msgs/msg/PoseWithCovariance'](
                    pose=self.pose(p, q), covariance=np.zeros(36, dtype=np.float64)))),
            ('/cam0/transform', self.transform_stamped(stamp_ns, 'world', 'cam0', p, q, seq)),
            ('/cam0/odom', t['nav_msgs/msg/Odometry'](
                header=self.header(stamp_ns, 'world', seq), child_frame_id='cam0',
                pose=t['geometry_msgs/msg/PoseWithCovariance'](
                    pose=self.pose(p, q), covariance=np.zeros(36, dtype=np.float64)),
                twist=t['geometry_msgs/msg/TwistWithCovariance'](
                    twist=t['geometry_msgs/msg/Twist'](linear=self.vec3((0.0, 0.0, 0.0)),
                                                       angular=self.vec3((0.0, 0.0, 0.0))),
                    covariance=np.zeros(36, dtype=np.float64)))),
            ('/tf', t['tf2_msgs/msg/TFMessage'](transforms=[
                self.transform_stamped(stamp_ns, 'world', 'base', *WORLD_BASE, seq),
                self.transform_stamped(stamp_ns, 'world', 'cam0', p, q, seq)])),
        ]
        if with_other:
            out.append(('/tf', t['tf2_msgs/msg/TFMessage'](transforms=[
                self.transform_stamped(stamp_ns, 'base', 'other_frame', *BASE_OTHER, seq)])))
        return out


def timeline(builder, imu, poses):
    """[(receive_ns, topic, msgtype, message)] in receive-time order, file order on ties."""
    types = dict(TOPICS)
    items = []
    for seq, (stamp, w, a) in enumerate(imu):
        items.append((stamp + IMU_RECEIVE_DELAY_NS, len(items), '/imu0', builder.imu(stamp, w, a, seq)))
    for seq, (stamp, p, q) in enumerate(poses):
        for topic, msg in builder.pose_messages(stamp, p, q, seq, seq % 10 == 0):
            items.append((stamp + POSE_RECEIVE_DELAY_NS, len(items), topic, msg))
    items.sort(key=lambda x: (x[0], x[1]))
    return [(t, topic, types[topic], msg) for t, _, topic, msg in items]


def write_bag(path, imu, poses, compression, chunk_threshold):
    b = Builder(Stores.ROS1_NOETIC)
    writer = Bag1Writer(path)
    if compression:
        writer.set_compression(getattr(Bag1Writer.CompressionFormat, compression.upper()))
    writer.chunk_threshold = chunk_threshold
    writer.open()
    conns = {topic: writer.add_connection(topic, msgtype, typestore=b.ts) for topic, msgtype in TOPICS}
    for t, topic, msgtype, msg in timeline(b, imu, poses):
        writer.write(conns[topic], t, bytes(b.ts.serialize_ros1(msg, msgtype)))
    writer.close()


def write_mcap(path, imu, poses, compression, chunk_size):
    b = Builder(Stores.ROS2_HUMBLE)
    kinds = {'none': CompressionType.NONE, 'lz4': CompressionType.LZ4, 'zstd': CompressionType.ZSTD}
    with open(path, 'wb') as f:
        writer = McapWriter(f, chunk_size=chunk_size, compression=kinds[compression])
        writer.start(profile='ros2', library='camimu tests/ros/make_recordings.py')
        channels, sequence = {}, {}
        for topic, msgtype in TOPICS:
            msgdef, _ = b.ts.generate_msgdef(msgtype, ros_version=2)
            schema = writer.register_schema(name=msgtype, encoding='ros2msg', data=msgdef.encode())
            channels[topic] = writer.register_channel(topic=topic, message_encoding='cdr',
                                                      schema_id=schema)
            sequence[topic] = 0
        for t, topic, msgtype, msg in timeline(b, imu, poses):
            writer.add_message(channel_id=channels[topic], log_time=t, publish_time=t,
                               sequence=sequence[topic], data=bytes(b.ts.serialize_cdr(msg, msgtype)))
            sequence[topic] += 1
        writer.finish()


def write_rosbag2(path, imu, poses, storage):
    b = Builder(Stores.ROS2_HUMBLE)
    plugin = {'mcap': StoragePlugin.MCAP, 'sqlite3': StoragePlugin.SQLITE3}[storage]
    with Bag2Writer(path, version=8, storage_plugin=plugin) as writer:
        conns = {topic: writer.add_connection(topic, msgtype, typestore=b.ts)
                 for topic, msgtype in TOPICS}
        for t, topic, msgtype, msg in timeline(b, imu, poses):
            writer.write(conns[topic], t, bytes(b.ts.serialize_cdr(msg, msgtype)))


def write_full(out, imu, poses):
    write_bag(out / 'sample.bag', imu, poses, None, 256 * 1024)
    write_bag(out / 'sample_bz2.bag', imu, poses, 'bz2', 256 * 1024)
    write_bag(out / 'sample_lz4.bag', imu, poses, 'lz4', 256 * 1024)
    for compression in ('none', 'lz4', 'zstd'):
        write_mcap(out / f'sample_{compression}.mcap', imu, poses, compression, 256 * 1024)
    write_rosbag2(out / 'sample_rosbags_mcap', imu, poses, 'mcap')
    write_rosbag2(out / 'sample_db3', imu, poses, 'sqlite3')


def fmt_ns(ns):
    return f'{ns // 1_000_000_000}.{ns % 1_000_000_000:09d}'


def small_readme():
    rows = []
    for stamp, w, a in SMALL_IMU:
        rows.append(f'| /imu0 | sensor_msgs/Imu | {fmt_ns(stamp)} | {fmt_ns(stamp + IMU_RECEIVE_DELAY_NS)}'
                    f' | w = ({w[0]}, {w[1]}, {w[2]}) rad/s, a = ({a[0]}, {a[1]}, {a[2]}) m/s^2 |')
    for topic, typ in TOPICS[1:]:
        for i, (stamp, p, q) in enumerate(SMALL_POSES):
            pose = f'p = ({p[0]}, {p[1]}, {p[2]}), q_xyzw = ({q[0]}, {q[1]}, {q[2]}, {q[3]})'
            if topic == '/tf':
                pose = f'world->base {WORLD_BASE}, world->cam0 {pose}'
            rows.append(f'| {topic} | {typ.replace("/msg/", "/")} | {fmt_ns(stamp)} | '
                        f'{fmt_ns(stamp + POSE_RECEIVE_DELAY_NS)} | {pose} |')
            if topic == '/tf' and i % 10 == 0:
                rows.append(f'| /tf | tf2_msgs/TFMessage | {fmt_ns(stamp)} | '
                            f'{fmt_ns(stamp + POSE_RECEIVE_DELAY_NS)} | only base->other_frame '
                            f'{BASE_OTHER} |')
    return f"""# ROS recording fixtures

Written by `tests/ros/make_recordings.py --small` (rosbags and mcap, not camimu; versions pinned
in `tests/ros/make_recordings.sh`); rerun it to regenerate, the bytes are the same.

| file | writer |
|---|---|
| small.bag | rosbags rosbag1 Writer, ROS 1 Noetic types, uncompressed chunks of ~4 KB (several chunks) |
| small_bz2.bag, small_lz4.bag | the same messages, bz2 and lz4 (LZ4 frame) chunk compression |
| small_lz4.mcap | mcap Writer, profile ros2, ros2msg schemas, CDR (ROS 2 Humble), lz4 chunks of ~1.5 KB |
| small.db3 (+ small.db3.metadata.yaml) | rosbags rosbag2 Writer, sqlite3 storage, CDR |
| truncated.bag, truncated.mcap | small.bag and small_lz4.mcap cut at 60 % of their length |

Receive (log) time = header stamp + 3 ms on /imu0 and + 7 ms on the pose topics; a file holds the
messages in receive-time order, the pose topics of one pose in the order of this table. Imu
orientation is (0, 0, 0, 1) with orientation_covariance[0] = -1 ("no orientation"), the other
covariances and the Odometry twist zero; frame ids: imu0, world (child cam0). ROS 1 header seq is
the message's index on its topic (the /tf messages of one pose share it).

| topic | type | header stamp s | receive s | values |
|---|---|---|---|---|
""" + '\n'.join(rows) + '\n'


def write_small(out):
    imu, poses = SMALL_IMU, SMALL_POSES
    write_bag(out / 'small.bag', imu, poses, None, 4000)
    write_bag(out / 'small_bz2.bag', imu, poses, 'bz2', 4000)
    write_bag(out / 'small_lz4.bag', imu, poses, 'lz4', 4000)
    write_mcap(out / 'small_lz4.mcap', imu, poses, 'lz4', 1500)
    with tempfile.TemporaryDirectory() as tmp:
        write_rosbag2(Path(tmp) / 'small', imu, poses, 'sqlite3')
        shutil.copyfile(Path(tmp) / 'small' / 'small.db3', out / 'small.db3')
        # 1 KB pages instead of 4 KB keep the committed fixture small; the tables are as written.
        con = sqlite3.connect(out / 'small.db3')
        con.execute('PRAGMA page_size = 1024')
        con.execute('VACUUM')
        con.close()
        shutil.copyfile(Path(tmp) / 'small' / 'metadata.yaml', out / 'small.db3.metadata.yaml')
    for src, dst in (('small.bag', 'truncated.bag'), ('small_lz4.mcap', 'truncated.mcap')):
        data = (out / src).read_bytes()
        (out / dst).write_bytes(data[:len(data) * 6 // 10])
    (out / 'README.md').write_text(small_readme(), encoding='utf-8')


def fingerprint(small):
    h = hashlib.sha256(Path(__file__).read_bytes())
    h.update(b'small' if small else b'full')
    if not small:
        for name in ('imu0.csv', 'cam0_vio_openvins.tum'):
            h.update((ROOT / 'data' / name).read_bytes())
    return h.hexdigest()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--out', required=True, type=Path)
    ap.add_argument('--small', action='store_true', help='the tiny committed fixture set')
    args = ap.parse_args()
    out = args.out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    stamp_file = out / ('.small_stamp' if args.small else '.stamp')
    fp = fingerprint(args.small)
    if not args.small and stamp_file.exists() and stamp_file.read_text() == fp:
        print(f'{out}: up to date')
        return 0
    # The writers refuse existing paths: build in a fresh folder beside, then move into place.
    with tempfile.TemporaryDirectory(dir=out) as tmp:
        work = Path(tmp)
        if args.small:
            write_small(work)
        else:
            write_full(work, *read_sample())
        for item in sorted(work.iterdir()):
            target = out / item.name
            if target.is_dir():
                shutil.rmtree(target)
            elif target.exists():
                target.unlink()
            shutil.move(str(item), str(target))
    if not args.small:
        stamp_file.write_text(fp)
    print(f'{out}: written')
    return 0


if __name__ == '__main__':
    sys.exit(main())
