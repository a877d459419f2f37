#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (docs/reliability.md), written to OUT/<target>/.

Built at fuzz time from ../shared/data (its point clouds, cut to a few points and rewritten in
every encoding and in PLY), the repository's own YAML and schemas, and the hostile cases of the
bad-input matrix (tests/cli/test_bad_input.cpp). Nothing here is copied into the repository.

Usage: make_seeds.py OUT [SHARED_DATA]
"""
import glob
import hashlib
import json
import os
import re
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(HERE)


def write(out, target, data):
    if isinstance(data, str):
        data = data.encode()
    d = os.path.join(out, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, hashlib.sha1(data).hexdigest()[:16]), "wb") as f:
        f.write(data)


# ---- LZF, as PCL's binary_compressed uses it ----------------------------------------------------

def lzf_decompress(data, size):
    out = bytearray()
    i = 0
    while i < len(data) and len(out) < size:
        ctrl = data[i]
        i += 1
        if ctrl < 32:
            out += data[i:i + ctrl + 1]
            i += ctrl + 1
            continue
        length = ctrl >> 5
        if length == 7:
            length += data[i]
            i += 1
        back = ((ctrl & 0x1F) << 8) + data[i] + 1
        i += 1
        length += 2
        if back >= length:
            start = len(out) - back
            out += out[start:start + length]
        else:
            for _ in range(length):
                out.append(out[-back])
    return bytes(out)


def lzf_compress(data):
    out, lit, table, i, n = bytearray(), bytearray(), {}, 0, len(data)

    def flush():
        nonlocal lit
        while lit:
            out.append(len(lit[:32]) - 1)
            out.extend(lit[:32])
            lit = lit[32:]

    while i < n:
        if i + 2 < n:
            key = bytes(data[i:i + 3])
            ref = table.get(key)
            table[key] = i
            if ref is not None and i - ref - 1 < 8192:
                length, limit = 3, min(264, n - i)
                while length < limit and data[ref + length] == data[i + length]:
                    length += 1
                flush()
                off, code = i - ref - 1, length - 2
                if code < 7:
                    out.append((code << 5) | (off >> 8))
                else:
                    out.append((7 << 5) | (off >> 8))
                    out.append(code - 7)
                out.append(off & 0xFF)
                i += length
                continue
        lit.append(data[i])
        i += 1
    flush()
    return bytes(out)


# ---- point clouds -------------------------------------------------------------------------------

SIZES = {"F": {4: "f", 8: "d"}, "I": {1: "b", 2: "h", 4: "i"}, "U": {1: "B", 2: "H", 4: "I"}}


def read_pcd(path):
    """(header dict, list of points as tuples of values) of a shared PCD file."""
    raw = open(path, "rb").read()
    pos, header = 0, {}
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode("ascii", "replace").split()
        pos = end + 1
        if not line or line[0].startswith("#"):
            continue
        header[line[0]] = line[1:]
        if line[0] == "DATA":
            break
    fields = header["FIELDS"]
    sizes = [int(s) for s in header["SIZE"]]
    types = header["TYPE"]
    fmt = "<" + "".join(SIZES[t][s] for t, s in zip(types, sizes))
    n = int(header["WIDTH"][0]) * int(header.get("HEIGHT", ["1"])[0])
    body = raw[pos:]
    data = header["DATA"][0]
    if data == "ascii":
        rows = [r.split() for r in body.decode().splitlines() if r.strip()]
        conv = [float if t == "F" else int for t in types]
        points = [tuple(c(v) for c, v in zip(conv, r)) for r in rows]
    else:
        step = struct.calcsize(fmt)
        if data == "binary_compressed":
            csize, usize = struct.unpack("<II", body[:8])
            soa = lzf_decompress(body[8:8 + csize], usize)
            cols, off = [], 0
            for t, s in zip(types, sizes):
                cols.append(struct.unpack("<%d%s" % (n, SIZES[t][s]), soa[off:off + n * s]))
                off += n * s
            points = list(zip(*cols))
        else:
            points = [struct.unpack_from(fmt, body, i * step) for i in range(n)]
    return {"fields": fields, "sizes": sizes, "types": types, "fmt": fmt}, points


def sample(points, k):
    """k points spread over the cloud, valid ones first (mOSD frames start with NaN rows)."""
    valid = [p for p in points if all(v == v for v in p)]
    pool = valid if len(valid) >= k else points
    step = max(1, len(pool) // k)
    return pool[::step][:k]


def pcd_bytes(h, points, data, width=None):
    n = len(points)
    width = width or n
    head = ("VERSION 0.7\nFIELDS %s\nSIZE %s\nTYPE %s\nCOUNT %s\nWIDTH %d\nHEIGHT %d\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS %d\nDATA %s\n") % (
        " ".join(h["fields"]), " ".join(map(str, h["sizes"])), " ".join(h["types"]),
        " ".join("1" for _ in h["fields"]), width, n // width, n, data)
    if data == "ascii":
        return head + "".join(" ".join(repr(v) if isinstance(v, float) else str(v) for v in p) + "\n"
                              for p in points)
    if data == "binary":
        return head.encode() + b"".join(struct.pack(h["fmt"], *p) for p in points)
    soa = b"".join(struct.pack("<%d%s" % (n, h["fmt"][1 + i]), *[p[i] for p in points])
                   for i in range(len(h["fields"])))
    packed = lzf_compress(soa)
    return head.encode() + struct.pack("<II", len(packed), len(soa)) + packed


def ply_bytes(points, fmt):
    n = len(points)
    head = ("ply\nformat %s 1.0\ncomment from shared data\nelement vertex %d\nproperty float x\n"
            "property float y\nproperty float z\nproperty float nx\nproperty float ny\n"
            "property float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
            "property uint label\nelement face 1\nproperty list uchar int vertex_indices\n"
            "end_header\n") % (fmt, n)
    rows = [(p[0], p[1], p[2], 0.0, 0.0, 1.0, 10 * i % 256, 20, 30, i) for i, p in enumerate(points)]
    if fmt == "ascii":
        body = "".join("%r %r %r %r %r %r %d %d %d %d\n" % r for r in rows) + "3 0 1 2\n"
        return (head + body).encode()
    e = "<" if fmt == "binary_little_endian" else ">"
    body = b"".join(struct.pack(e + "ffffffBBBI", *r) for r in rows)
    return head.encode() + body + struct.pack(e + "Biii", 3, 0, 1, 2)


def xyz_of(h, p):
    idx = [h["fields"].index(a) for a in "xyz"]
    return tuple(float(p[i]) for i in idx)


def layout(path):
    """The header lines that fix a file's layout (FIELDS .. DATA without the counts)."""
    head = open(path, "rb").read(2048).split(b"\nDATA")[0]
    return tuple(l for l in head.split(b"\n") if l.split(b" ")[0] in (b"FIELDS", b"SIZE", b"TYPE", b"HEIGHT"))


def clouds(out, shared):
    layouts = {}
    for path in sorted(glob.glob(os.path.join(shared, "**", "*.pcd"), recursive=True)):
        layouts.setdefault(layout(path), path)  # one file per layout is read
    for path in layouts.values():
        h, points = read_pcd(path)
        few = sample(points, 8)
        for data in ("ascii", "binary", "binary_compressed"):
            write(out, "pcd", pcd_bytes(h, few, data))
            write(out, "pcd", pcd_bytes(h, few, data, width=4))  # organized 4 x 2
        for fmt in ("ascii", "binary_little_endian", "binary_big_endian"):
            write(out, "ply", ply_bytes([xyz_of(h, p) for p in few[:4]], fmt))


# ---- the matrix's hostile cases -----------------------------------------------------------------

def le32(v):
    return struct.pack("<I", v)


def plugin_abi():
    """kPluginAbiVersion from primgrasp/plugin.h: seeds of another ABI are refused at once."""
    with open(os.path.join(REPO, "core", "include", "primgrasp", "plugin.h")) as f:
        return int(re.search(r"kPluginAbiVersion = (\d+);", f.read()).group(1))


def hostile_clouds(out):
    def hdr(n, data, extra=""):
        return ("VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH %d\nHEIGHT 1\nPOINTS %d\n%s"
                "DATA %s\n") % (n, n, extra, data)
    lit = b"\x0b" + b"a" * 12
    write(out, "pcd", hdr(100000, "binary_compressed").encode() + le32(13) + le32(12) + lit)
    write(out, "pcd", hdr(100000, "binary_compressed").encode() + le32(13) + le32(600000) + lit)
    write(out, "pcd", hdr(1, "binary_compressed").encode() + le32(14) + le32(12) + b"\x0c" + b"a" * 13)
    write(out, "pcd", hdr(1, "binary_compressed").encode() + le32(2) + le32(12) + b"\x20\x05")
    write(out, "pcd", hdr(200000000, "binary"))
    write(out, "pcd", hdr(1, "ascii") + "abc def ghi\n")
    write(out, "pcd", hdr(2, "ascii") + "0 0 1\n0 100\n")
    write(out, "pcd", hdr(1, "bzip2") + "BZh91AY&SY")
    write(out, "pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -1\nHEIGHT 1\nDATA ascii\n")
    write(out, "pcd", "FIELDS x y z _\nSIZE 4 4 4 4\nTYPE F F F U\nCOUNT 1 1 1 3\nWIDTH 1\nDATA ascii\n"
                      "0 0 1 1 2 3\n")
    write(out, "pcd", "FIELDS x y z normal_x normal_y normal_z label rgb\nSIZE 8 8 8 4 4 4 2 4\n"
                      "TYPE F F F F F F U I\nWIDTH 2\nDATA ascii\n1 2 3 0 0 1 7 255\nnan nan nan nan "
                      "nan nan 0 -1\n")
    write(out, "ply", "ply\nformat ascii 1.0\nelement vertex 200000000\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n0 0 1\n")
    write(out, "ply", "ply\nformat ascii 1.0\nelement vertex -5\nproperty float x\nend_header\n")
    write(out, "ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n0 0 1\nfoo bar baz\n")


# ---- YAML: configs, scenes ----------------------------------------------------------------------

def alias_bomb(key):
    y = key + ": [&a0 [x, x, x, x, x, x, x, x, x]"
    for i in range(1, 10):
        y += ",\n  &a%d [%s]" % (i, ", ".join(["*a%d" % (i - 1)] * 9))
    return y + "]\n"


def to_yaml(v, indent=""):
    if isinstance(v, dict):
        return "".join("%s%s:%s" % (indent, k, ("\n" + to_yaml(x, indent + "  ")) if isinstance(x, dict) and x
                                    else " " + json.dumps(x) + "\n") for k, x in v.items())
    return json.dumps(v) + "\n"


def defaults(schema):
    out = {}
    for k, s in schema.get("properties", {}).items():
        if "default" in s and not (s.get("type") == "object"):
            out[k] = s["default"]
        elif s.get("type") == "object" and "properties" in s:
            out[k] = defaults(s)
    return out


def plugin_schemas():
    texts = []
    for path in glob.glob(os.path.join(REPO, "plugins", "*", "*", "*.cpp")):
        for m in re.finditer(r'R"([a-z]*)\((\{.*?\})\)\1"', open(path).read(), re.S):
            texts.append((os.path.basename(os.path.dirname(path)), m.group(2)))
    return texts


def configs(out):
    core = json.load(open(os.path.join(REPO, "schemas", "config.schema.json")))
    write(out, "config", to_yaml(defaults(core)))
    for name, text in plugin_schemas():
        try:
            write(out, "config", to_yaml({name: defaults(json.loads(text))}))
        except ValueError:
            pass
    for path in glob.glob(os.path.join(REPO, "plugins", "robots", "*", "grippers", "*.yaml")):
        write(out, "config", "robot: %s\n" % os.path.basename(path)[:-5])
        write(out, "config", open(path).read().replace("plugin: ", "robot: "))
    for path in glob.glob(os.path.join(REPO, "docs", "*.md")):
        for m in re.finditer(r"```yaml\n(.*?)```", open(path).read(), re.S):
            write(out, "config", m.group(1))
            write(out, "scene", m.group(1))
    write(out, "config", "frame:\n  mode: camera_to_base\n  camera_to_base: [[1, 0, 0, 0], [0, -1, 0, 0], "
                         "[0, 0, -1, 1], [0, 0, 0, 1]]\nworkspace: {min: [-1, -1, 0.005], max: [1, 1, 0.5]}\n")
    write(out, "config", alias_bomb("selection"))
    write(out, "config", "robot: " + "a" * 1000 + "\n")
    write(out, "config", "primitives: [sphere, " + "1" * 300 + "]\n")
    write(out, "config", "threads: 1\n---\nthreads: 2\n")
    write(out, "config", "sphere: {ransac: {max_iterations: 2000000000}}\n")
    write(out, "config", "sphere: {band: [0, 0.5]}\nprimitives: [sphere, box]\n")
    write(out, "config", "selection: " + "[" * 70 + "]" * 70 + "\n")
    write(out, "config", "robot: mico\nmico: {finger_length: 0.05}\nthreads: 2\nselection: {method: paper}\n")


def scenes(out):
    demo = open(os.path.join(REPO, "hosts", "cli", "demo", "scene.yaml")).read()
    write(out, "scene", demo)
    small = "sensor: {width: 16, height: 12, fx: 13, fy: 13, cx: 7.5, cy: 5.5}\n"
    objects = [
        "{type: sphere, radius: 0.04, position: [0, 0.1]}",
        "{type: cylinder, radius: 0.04, height: 0.1, position: [0.1, 0], handle: {direction_deg: 90}}",
        "{type: cylinder, radius: 0.03, height: 0.1, position: [0, 0], open_top: true, wall: 0.004}",
        "{type: cylinder, radius: 0.03, height: 0.2, position: [0, 0], pose: lateral, yaw_deg: 30}",
        "{type: box, size: [0.1, 0.05, 0.2], position: [-0.1, 0], yaw_deg: 20}",
        "{type: bowl, radius: 0.08, height: 0.05, position: [0, -0.1]}",
        "{type: ellipsoid, radii: [0.05, 0.03, 0.02], position: [0.05, 0.05]}",
        "{type: mesh, file: mug.obj, position: [0, 0], scale: 1.0, class: cylinder}",
    ]
    for o in objects:
        write(out, "scene", small + "seed: 3\ntable: {size: [1, 0.6]}\nobjects: [%s]\n" % o)
    write(out, "scene", small + "objects: [%s]\n" % ", ".join(objects[:7]))
    write(out, "scene", alias_bomb("objects"))
    write(out, "scene", "sensor: {width: 8192, height: 8192}\n")
    write(out, "scene", small + "objects: [{type: cylinder, radius: 0.04, height: 0.1, position: [0, 0], "
                                "handle: {tube: 0.05}}]\n")


# ---- JSON: detections, trajectories; plugin descriptors -----------------------------------------

def detection(pose, indices=False, extra=None):
    obj = {"id": 0, "num_points": 9, "centroid": [0, 0, 0], "delta": 0.5, "band": "sphere",
           "explained": {"sphere": 0.9}, "primitive": {"type": "sphere", "params": {"center": [0, 0, 0.1],
                                                                                  "radius": [0.03]},
                                                        "rmse": 0.001, "num_inliers": 9},
           "grasps": [{"kind": "top", "label": "top", "g_p": [0, 0, 0.1], "g_p_offset": [0, 0, 0.12],
                       "g1": [1, 0, 0], "g2": [0, 1, 0], "pose": pose, "pre_grasp": pose,
                       "object_width": 0.06, "fits_gripper": True, "score": None}]}
    if indices:
        obj["indices"] = list(range(9))
    d = {"schema_version": "1.0", "input": {"path": "x.pcd", "points": 307200, "organized": True,
                                            "width": 640, "height": 480},
         "frame": {"source": "support_plane", "camera_to_base": pose},
         "support_plane": {"normal": [0, 0, 1], "offset": -0.7, "inliers": 100},
         "objects": [obj, dict(obj, id=1, primitive=None, no_primitive_reason="too few points", grasps=[])],
         "timing_ms": {"total": 10.5, "segmentation": 2.0}}
    d.update(extra or {})
    return json.dumps(d, indent=2)


def detections(out):
    rigid = [[1, 0, 0, 0.1], [0, 0, -1, 0.2], [0, 1, 0, 0.3], [0, 0, 0, 1]]
    write(out, "detection", detection(rigid))
    write(out, "detection", detection(rigid, indices=True))
    write(out, "detection", detection([[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]))
    write(out, "detection", detection(rigid, extra={"schema_version": "2.0"}))
    write(out, "detection", "{}")
    write(out, "detection", "[" * 40)
    write(out, "detection", '{"objects": [\n  {"id": 0,\n')


def trajectories(out):
    write(out, "trajectory", "t,x,y,z,qx,qy,qz,qw\n# comment\n0,0,0,0.5,0,0,0,1\n0.1,0.01,0.5,0.4,0,0,0.1,1\n")
    write(out, "trajectory", '{"t": 0, "x": 0, "y": 0, "z": 0.5, "qx": 0, "qy": 0, "qz": 0, "qw": 1}\n'
                             '{"t": 1, "x": 0.1, "y": 0.4, "z": 0.2, "qx": 0, "qy": 0, "qz": 0.7, "qw": 0.7}\n')
    write(out, "trajectory", "0,0,0,0.5,0,0,1e200,1e200\n1,0,0,0.4,nan,0,0,1\n0.5,0,0,0,0,0,0,0\n")
    write(out, "trajectory", "0,0,0,0.5,0,0,0,1\n" + '{"t": ' + "[" * 50 + "\n")
    write(out, "trajectory", "1,2,3\n,,,,,,,\n0,abc,0,0,0,0,0,1\n")


def descriptors(out):
    texts = [t for _, t in plugin_schemas()]
    texts += [open(p).read() for p in glob.glob(os.path.join(REPO, "schemas", "*.json"))]
    texts += ['{}', '{"type": "object", "properties": {"a": {"$ref": "#"}}}', 'true',
              '{"properties": 5}', '{"type": "object", "properties": {"n": {"type": "string", '
              '"pattern": "^[a-z]+$", "default": "' + "a" * 300 + '"}}}']
    abi = plugin_abi()
    for kind in (1, 2, 3, 4, 5):
        serves = b"\x00sphere" if kind == 5 else b""
        for flags in (3, 7, 11):
            for text in texts:
                write(out, "plugin_descriptor", le32(abi) + bytes([kind, flags]) +
                      b"fuzzp\x001.0.0\x00" + text.encode() + serves)
    write(out, "plugin_descriptor", le32(abi - 1) + bytes([1, 3]) + b"old\x001.0.0\x00{}")
    write(out, "plugin_descriptor", le32(abi) + bytes([9, 3]) + b"Bad-Name\x00\x00{")


def main():
    out = sys.argv[1]
    shared = sys.argv[2] if len(sys.argv) > 2 else os.path.join(REPO, "..", "shared", "data")
    if os.path.isdir(shared):
        clouds(out, shared)
    else:
        print("make_seeds: no shared data at %s; cloud seeds from the hostile cases only" % shared)
    hostile_clouds(out)
    configs(out)
    scenes(out)
    detections(out)
    trajectories(out)
    descriptors(out)
    for t in sorted(os.listdir(out)):
        print("make_seeds: %-18s %4d seeds" % (t, len(os.listdir(os.path.join(out, t)))))


if __name__ == "__main__":
    main()
