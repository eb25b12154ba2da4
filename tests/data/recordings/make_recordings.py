#!/usr/bin/env python3
"""Writes the tiny recordings under tests/data/recordings (run from anywhere).

Each file follows its format's published description, written here from
scratch with the Python standard library only (struct, zlib, bz2), so the
fixtures are independent of objscan's readers and of any recorder:

  realsense_{none,bz2,lz4}.bag  ROS bag 2.0 (http://wiki.ros.org/Bags/Format/2.0)
                                in librealsense's layout (ros_file_format.h):
                                chunks uncompressed, bzip2, LZ4 frame format
                                (https://github.com/lz4/lz4/blob/dev/doc/lz4_Frame_format.md,
                                a small LZ4 block compressor and xxHash32 below)
  realsense_depth_only.bag      the same without a Color stream (bad input)
  elasticfusion.klg             ElasticFusion's .klg (RawLogReader.cpp)
  scannet.sens                  ScanNet's .sens, version 4 (SensorData.h):
                                JPEG colour of another size, zlib depth, poses
  scannet_raw.sens              raw colour and raw depth, one camera

JPEG colour is baseline greyscale with flat 8x8 blocks (only DC
coefficients), written by the small encoder below (ITU T.81, Annex K's DC
table). Pixel values follow the formulas below, which
tests/io/recordings/*_test.cpp check.

  depth raw(x, y, k)  = 1000 + 10 x + 100 y + k    (0 at x = y = 0)
  colour(x, y, k)     = (16 x, 20 y, 40 k)          (raw colour)
  grey block (bx, by, k) = 40 + 30 bx + 50 by + 10 k  (JPEG colour, 8x8 blocks)
"""
import bz2
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
W, H = 16, 12


def depth_raw(x, y, k):
    return 0 if x == 0 and y == 0 else 1000 + 10 * x + 100 * y + k


def depth_bytes(w, h, k):
    return b"".join(struct.pack("<H", depth_raw(x, y, k)) for y in range(h) for x in range(w))


def color_bytes(w, h, k, bgr=False):
    out = bytearray()
    for y in range(h):
        for x in range(w):
            rgb = (16 * x, 20 * y, 40 * k)
            out += bytes(rgb[::-1] if bgr else rgb)
    return bytes(out)


def grey_level(bx, by, k):
    return 40 + 30 * bx + 50 * by + 10 * k


# ---------------------------------------------------------------- JPEG ----
DC_BITS = [0, 1, 5, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0]  # T.81 Table K.3
DC_VALS = list(range(12))


def huffman_codes(bits, vals):
    codes, code, k = {}, 0, 0
    for length in range(1, 17):
        for _ in range(bits[length - 1]):
            codes[vals[k]] = (code, length)
            code += 1
            k += 1
        code <<= 1
    return codes


class BitWriter:
    def __init__(self):
        self.out, self.acc, self.n = bytearray(), 0, 0

    def put(self, value, length):
        for i in range(length - 1, -1, -1):
            self.acc = (self.acc << 1) | ((value >> i) & 1)
            self.n += 1
            if self.n == 8:
                self.out.append(self.acc)
                if self.acc == 0xFF:
                    self.out.append(0)  # byte stuffing
                self.acc, self.n = 0, 0

    def flush(self):
        while self.n:
            self.put(1, 1)
        return bytes(self.out)


def jpeg_grey(w, h, level):
    """Baseline greyscale JPEG; 8x8 block (bx, by) has grey level(bx, by)."""
    def seg(marker, payload):
        return struct.pack(">BBH", 0xFF, marker, len(payload) + 2) + payload
    dc = huffman_codes(DC_BITS, DC_VALS)
    eob = (0, 1)  # the AC table holds one symbol, EOB (0x00), code "0"
    bw, pred = BitWriter(), 0
    for by in range((h + 7) // 8):
        for bx in range((w + 7) // 8):
            coef = 8 * (level(bx, by) - 128)  # the DC term of a flat block (quantiser 1)
            diff, pred = coef - pred, coef
            size = abs(diff).bit_length()
            bw.put(*dc[size])
            if size:
                bw.put(diff if diff > 0 else diff + (1 << size) - 1, size)
            bw.put(*eob)
    return (b"\xFF\xD8" + seg(0xDB, b"\x00" + bytes([1] * 64)) +
            seg(0xC0, struct.pack(">BHHBBBB", 8, h, w, 1, 1, 0x11, 0)) +
            seg(0xC4, b"\x00" + bytes(DC_BITS) + bytes(DC_VALS)) +
            seg(0xC4, b"\x10" + bytes([1] + [0] * 15) + b"\x00") +
            seg(0xDA, bytes([1, 1, 0x00, 0, 63, 0])) + bw.flush() + b"\xFF\xD9")


# ----------------------------------------------------------------- LZ4 ----
def xxh32(data, seed=0):
    p1, p2, p3, p4, p5 = 2654435761, 2246822519, 3266489917, 668265263, 374761393
    m = 0xFFFFFFFF
    rotl = lambda v, r: ((v << r) | (v >> (32 - r))) & m
    n, i = len(data), 0
    if n >= 16:
        v = [(seed + p1 + p2) & m, (seed + p2) & m, seed & m, (seed - p1) & m]
        while i <= n - 16:
            for j in range(4):
                lane = struct.unpack_from("<I", data, i + 4 * j)[0]
                v[j] = (rotl((v[j] + lane * p2) & m, 13) * p1) & m
            i += 16
        h = (rotl(v[0], 1) + rotl(v[1], 7) + rotl(v[2], 12) + rotl(v[3], 18)) & m
    else:
        h = (seed + p5) & m
    h = (h + n) & m
    while i + 4 <= n:
        h = (rotl((h + struct.unpack_from("<I", data, i)[0] * p3) & m, 17) * p4) & m
        i += 4
    while i < n:
        h = (rotl((h + data[i] * p5) & m, 11) * p1) & m
        i += 1
    h ^= h >> 15
    h = (h * p2) & m
    h ^= h >> 13
    h = (h * p3) & m
    return h ^ (h >> 16)


def lz4_block(src):
    """LZ4 block format, greedy 4-byte matches; the last 5 bytes stay literals
    and no match starts in the last 12 (the format's end-of-block rules)."""
    def length_bytes(n):
        out = bytearray()
        while n >= 255:
            out.append(255)
            n -= 255
        out.append(n)
        return bytes(out)

    out, table, anchor, i, n = bytearray(), {}, 0, 0, len(src)
    while i + 12 <= n:
        key = src[i:i + 4]
        cand = table.get(key)
        table[key] = i
        if cand is None or i - cand > 65535:
            i += 1
            continue
        length = 4
        while i + length < n - 5 and src[cand + length] == src[i + length]:
            length += 1
        lit = i - anchor
        token = (min(lit, 15) << 4) | min(length - 4, 15)
        out.append(token)
        if lit >= 15:
            out += length_bytes(lit - 15)
        out += src[anchor:i] + struct.pack("<H", i - cand)
        if length - 4 >= 15:
            out += length_bytes(length - 19)
        i += length
        anchor = i
    lit = n - anchor
    out.append(min(lit, 15) << 4)
    if lit >= 15:
        out += length_bytes(lit - 15)
    return bytes(out + src[anchor:])


def lz4_frame(data):
    flg, bd = 0x64, 0x40  # version 01, independent blocks, content checksum; 64 KB blocks
    out = bytearray(struct.pack("<I", 0x184D2204) + bytes([flg, bd, (xxh32(bytes([flg, bd])) >> 8) & 0xFF]))
    for start in range(0, len(data), 65536):
        block = data[start:start + 65536]
        packed = lz4_block(block)
        if len(packed) < len(block):
            out += struct.pack("<I", len(packed)) + packed
        else:
            out += struct.pack("<I", len(block) | 0x80000000) + block
    return bytes(out + struct.pack("<II", 0, xxh32(data)))


# ------------------------------------------------------------- ROS bag ----
MD5 = {"sensor_msgs/Image": "060021388200f6f0f447d0fcd9c64743",
       "sensor_msgs/CameraInfo": "c9a58c1b0b154e0e6da7578cb991d214",
       "std_msgs/Float32": "73fcbf46b49191e672908e50842a83d4",
       "std_msgs/UInt32": "304a39449588c7f8ce2df6e8001c5fce",
       "geometry_msgs/Transform": "ac9eff44abf714214112b05d54a3cf9b"}
DEFINITION = {"sensor_msgs/Image": "Header header\nuint32 height\nuint32 width\nstring encoding\n"
                                   "uint8 is_bigendian\nuint32 step\nuint8[] data\n",
              "sensor_msgs/CameraInfo": "Header header\nuint32 height\nuint32 width\nstring distortion_model\n"
                                        "float64[] D\nfloat64[9] K\nfloat64[9] R\nfloat64[12] P\n"
                                        "uint32 binning_x\nuint32 binning_y\nRegionOfInterest roi\n",
              "std_msgs/Float32": "float32 data\n", "std_msgs/UInt32": "uint32 data\n",
              "geometry_msgs/Transform": "Vector3 translation\nQuaternion rotation\n"}


def ros_string(s):
    b = s.encode()
    return struct.pack("<I", len(b)) + b


def ros_header(seq, t, frame_id=""):
    sec = int(t)
    return struct.pack("<III", seq, sec, int(round((t - sec) * 1e9))) + ros_string(frame_id)


def ros_image(seq, t, w, h, encoding, step, data, depth_units=None):
    msg = (ros_header(seq, t, "1" if depth_units is not None else "") + struct.pack("<II", h, w) +
           ros_string(encoding) + struct.pack("<BI", 0, step) + struct.pack("<I", len(data)) + data)
    return msg + (struct.pack("<f", depth_units) if depth_units is not None else b"")


def ros_camera_info(w, h, fx, fy, cx, cy):
    k = [fx, 0, cx, 0, fy, cy, 0, 0, 1]
    r = [1, 0, 0, 0, 1, 0, 0, 0, 1]
    p = [fx, 0, cx, 0, 0, fy, cy, 0, 0, 0, 1, 0]
    return (ros_header(0, 0.0) + struct.pack("<II", h, w) + ros_string("Brown Conrady") +
            struct.pack("<I5d", 5, 0, 0, 0, 0, 0) + struct.pack("<9d", *k) + struct.pack("<9d", *r) +
            struct.pack("<12d", *p) + struct.pack("<II", 0, 0) + struct.pack("<IIIIB", 0, 0, 0, 0, 0))


def ros_transform(t, q=(0.0, 0.0, 0.0, 1.0)):
    return struct.pack("<7d", *t, *q)


def field(name, value):
    b = name.encode() + b"=" + value
    return struct.pack("<I", len(b)) + b


def record(fields, data):
    header = b"".join(field(k, v) for k, v in fields)
    return struct.pack("<I", len(header)) + header + struct.pack("<I", len(data)) + data


def time_bytes(t):
    sec = int(t)
    return struct.pack("<II", sec, int(round((t - sec) * 1e9)))


def u32(v):
    return struct.pack("<I", v)


class Bag:
    def __init__(self, compression):
        self.compression, self.connections, self.chunks = compression, {}, []

    def connection(self, topic, type_):
        if topic not in self.connections:
            self.connections[topic] = (len(self.connections), type_)
        return self.connections[topic][0]

    def connection_record(self, topic):
        conn, type_ = self.connections[topic]
        data = b"".join(field(k, v.encode()) for k, v in
                        [("topic", topic), ("type", type_), ("md5sum", MD5[type_]),
                         ("message_definition", DEFINITION[type_])])
        return record([("op", b"\x07"), ("conn", u32(conn)), ("topic", topic.encode())], data)

    def chunk(self, messages):
        """One chunk holding [(topic, type, time, data)]."""
        self.chunks.append([(self.connection(topic, type_), topic, t, data) for topic, type_, t, data in messages])

    def write(self, path):
        body, chunk_infos = bytearray(), []
        base = len(b"#ROSBAG V2.0\n") + 4096
        seen = set()
        for messages in self.chunks:
            raw, index = bytearray(), {}
            for conn, topic, t, data in messages:
                if topic not in seen:  # a connection's record precedes its first message
                    raw += self.connection_record(topic)
                    seen.add(topic)
                index.setdefault(conn, []).append((t, len(raw)))
                raw += record([("op", b"\x02"), ("conn", u32(conn)), ("time", time_bytes(t))], data)
            raw = bytes(raw)
            packed = {"none": lambda b: b, "bz2": bz2.compress, "lz4": lz4_frame}[self.compression](raw)
            pos = base + len(body)
            body += record([("op", b"\x05"), ("compression", self.compression.encode()), ("size", u32(len(raw)))],
                           packed)
            for conn, entries in index.items():
                body += record([("op", b"\x04"), ("ver", u32(1)), ("conn", u32(conn)), ("count", u32(len(entries)))],
                               b"".join(time_bytes(t) + u32(off) for t, off in entries))
            times = [t for _, _, t, _ in messages]
            chunk_infos.append((pos, min(times), max(times), {c: len(e) for c, e in index.items()}))
        index_pos = base + len(body)
        for topic in self.connections:
            body += self.connection_record(topic)
        for pos, t0, t1, counts in chunk_infos:
            body += record([("op", b"\x06"), ("ver", u32(1)), ("chunk_pos", struct.pack("<Q", pos)),
                            ("start_time", time_bytes(t0)), ("end_time", time_bytes(t1)),
                            ("count", u32(len(counts)))],
                           b"".join(u32(c) + u32(n) for c, n in counts.items()))
        fields = [("op", b"\x03"), ("index_pos", struct.pack("<Q", index_pos)),
                  ("conn_count", u32(len(self.connections))), ("chunk_count", u32(len(self.chunks)))]
        header = record(fields, b"")
        header = record(fields, b" " * (4096 - len(header)))  # padded to 4096 bytes, as rosbag does
        with open(path, "wb") as f:
            f.write(b"#ROSBAG V2.0\n" + header + bytes(body))


DEPTH = "/device_0/sensor_0/Depth_0"
COLOR = "/device_0/sensor_1/Color_0"


def realsense_bag(path, compression, bgr=False, own_units=False, with_color=True):
    bag = Bag(compression)
    static = [("/file_version", "std_msgs/UInt32", 0.0, u32(3)),
              (DEPTH + "/info/camera_info", "sensor_msgs/CameraInfo", 0.0, ros_camera_info(W, H, 20, 20, 7.5, 5.5)),
              (DEPTH + "/tf/0", "geometry_msgs/Transform", 0.0, ros_transform((0.0, 0.0, 0.0)))]
    if with_color:
        static += [(COLOR + "/info/camera_info", "sensor_msgs/CameraInfo", 0.0,
                    ros_camera_info(W, H, 20, 20, 7.5, 5.5)),
                   (COLOR + "/tf/0", "geometry_msgs/Transform", 0.0, ros_transform((0.015, 0.0, 0.0)))]
    if not own_units:
        static.append(("/device_0/sensor_0/option/Depth Units/value", "std_msgs/Float32", 0.0,
                       struct.pack("<f", 0.001)))
    bag.chunk(static)
    for k in range(3):
        t = 1.0 + k / 30.0
        msgs = [(DEPTH + "/image/data", "sensor_msgs/Image", t,
                 ros_image(k, 1000.0 + t, W, H, "mono16", 2 * W, depth_bytes(W, H, k),
                           0.001 if own_units else None))]
        if with_color:
            msgs.append((COLOR + "/image/data", "sensor_msgs/Image", t + 0.002,
                         ros_image(k, 1000.0 + t + 0.002, W, H, "bgr8" if bgr else "rgb8", 3 * W,
                                   color_bytes(W, H, k, bgr))))
        bag.chunk(msgs)
    bag.write(path)


# ------------------------------------------------------------------ klg ----
def klg(path):
    w, h = 16, 16
    out = bytearray(struct.pack("<i", 4))
    for k in range(4):
        raw = depth_bytes(w, h, k)
        depth = raw if k == 0 else zlib.compress(raw)  # frame 0 stored raw: its size is w*h*2
        image = b"" if k == 3 else jpeg_grey(w, h, lambda bx, by: grey_level(bx, by, k))
        out += struct.pack("<qii", 1_000_000 + 33_333 * k, len(depth), len(image)) + depth + image
    with open(path, "wb") as f:
        f.write(bytes(out))


# ----------------------------------------------------------------- sens ----
def mat(m):
    return struct.pack("<16f", *[v for row in m for v in row])


def intrinsic(fx, fy, cx, cy):
    return [[fx, 0, cx, 0], [0, fy, cy, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def translation(tx, ty, tz):
    return [[1, 0, 0, tx], [0, 1, 0, ty], [0, 0, 1, tz], [0, 0, 0, 1]]


def sens_pose(k):
    a = 0.1 * k
    return [[math.cos(a), -math.sin(a), 0, 0.1 * k], [math.sin(a), math.cos(a), 0, 0.0], [0, 0, 1, 0.5], [0, 0, 0, 1]]


def sens(path, raw):
    cw, ch = (W, H) if raw else (2 * W, 2 * H)
    color_k = intrinsic(20, 20, 7.5, 5.5) if raw else intrinsic(40, 40, 15.5, 11.5)
    depth_ext = translation(0, 0, 0) if raw else translation(0.01, 0, 0)
    out = bytearray(struct.pack("<IQ", 4, 9) + b"test-cam\0")
    out += mat(color_k) + mat(translation(0, 0, 0)) + mat(intrinsic(20, 20, 7.5, 5.5)) + mat(depth_ext)
    out += struct.pack("<iiIIIIfQ", 0 if raw else 2, 0 if raw else 1, cw, ch, W, H, 1000.0, 3)
    for k in range(3):
        pose = [[-math.inf] * 4] * 4 if (k == 1 and not raw) else sens_pose(k)
        color = color_bytes(cw, ch, k) if raw else jpeg_grey(cw, ch, lambda bx, by: grey_level(bx, by, k))
        depth = depth_bytes(W, H, k) if raw else zlib.compress(depth_bytes(W, H, k))
        t = 2_000_000 + 33_333 * k
        out += mat(pose) + struct.pack("<QQQQ", t, t, len(color), len(depth)) + color + depth
    out += struct.pack("<Q", 0)  # no IMU frames
    with open(path, "wb") as f:
        f.write(bytes(out))


def main():
    realsense_bag(os.path.join(HERE, "realsense_none.bag"), "none")
    realsense_bag(os.path.join(HERE, "realsense_bz2.bag"), "bz2", bgr=True)
    realsense_bag(os.path.join(HERE, "realsense_lz4.bag"), "lz4", own_units=True)
    realsense_bag(os.path.join(HERE, "realsense_depth_only.bag"), "none", with_color=False)
    klg(os.path.join(HERE, "elasticfusion.klg"))
    sens(os.path.join(HERE, "scannet.sens"), raw=False)
    sens(os.path.join(HERE, "scannet_raw.sens"), raw=True)


if __name__ == "__main__":
    main()
