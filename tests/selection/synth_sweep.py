#!/usr/bin/env python3
"""Development sweep of primitive selection on the virtual sensor (not a test; docs/primitives.md).

Renders one analytic object per scene (`primgrasp synth`, Kinect noise, the paper's set-up),
runs `primgrasp detect` with selection.method paper and compare, and prints per object the
true class, Delta, the band's primitive, the fitted one and the explained fractions, then the
count of wrong classes per method. Objects: spheres, closed cylinders upright / lateral / yawed,
mugs with a handle, boxes at yaw 0-90, several sizes, positions and noise seeds -- not the
objects asserted in tests/selection.

usage: synth_sweep.py BUILD_DIR [WORK_DIR] [extra]
  extra: instead, short wide closed cylinders (tins, closed "bowls") and more spheres
"""
import itertools, json, os, random, subprocess, sys

build = sys.argv[1]
work = sys.argv[2] if len(sys.argv) > 2 else "/tmp/primgrasp_synth_sweep"
os.makedirs(work, exist_ok=True)
cli = os.path.join(build, "bin", "primgrasp")
rng = random.Random(7)

def base_objects():
    objects = []
    for r in (0.028, 0.038, 0.047):
        objects.append(("sphere", {"type": "sphere", "radius": r}))
    for (r, h) in ((0.026, 0.11), (0.033, 0.12), (0.042, 0.09), (0.05, 0.16)):
        objects.append(("cylinder", {"type": "cylinder", "radius": r, "height": h}))
        objects.append(("cylinder", {"type": "cylinder", "radius": r, "height": h,
                                     "pose": "lateral", "yaw_deg": rng.choice([0, 30, 60, 90])}))
    for (r, h, d) in ((0.038, 0.1, 90), (0.042, 0.09, 20), (0.036, 0.11, 160)):
        objects.append(("cylinder", {"type": "cylinder", "radius": r, "height": h,
                                     "handle": {"direction_deg": d, "reach": 0.028, "tube": 0.006}}))
    for (size, yaw) in itertools.product(((0.08, 0.06, 0.19), (0.22, 0.16, 0.06),
                                          (0.07, 0.07, 0.07), (0.16, 0.04, 0.11)), (0, 30, 45, 80)):
        objects.append(("box", {"type": "box", "size": list(size), "yaw_deg": yaw}))
    return objects


def extra_objects():
    objects = []
    for (r, h) in ((0.06, 0.05), (0.08, 0.055), (0.07, 0.08), (0.045, 0.04)):
        objects.append(("cylinder", {"type": "cylinder", "radius": r, "height": h}))
    for r in (0.033, 0.042, 0.06):
        objects.append(("sphere", {"type": "sphere", "radius": r}))
    return objects


objects = extra_objects() if len(sys.argv) > 3 and sys.argv[3] == "extra" else base_objects()

def config(method):
    path = os.path.join(work, method + ".yaml")
    with open(path, "w") as f:
        f.write("selection: {method: %s}\n" % method)
    return path

methods = ("paper", "compare")
wrong = {m: 0 for m in methods}
print("| object | Delta | band | paper | compare | explained |")
print("|---|---|---|---|---|---|")
for k, (truth, obj) in enumerate(objects):
    obj = dict(obj)
    obj["position"] = [round(rng.uniform(-0.12, 0.12), 3), round(rng.uniform(-0.08, 0.08), 3)]
    scene = os.path.join(work, "scene%d.yaml" % k)
    with open(scene, "w") as f:
        f.write("seed: %d\nobjects:\n  - %s\n" % (100 + k, json.dumps(obj)))
    cloud = os.path.join(work, "scene%d.pcd" % k)
    subprocess.run([cli, "synth", scene, "--output", cloud], check=True, capture_output=True)
    row = {}
    for m in methods:
        out = subprocess.run([cli, "detect", cloud, "--config", config(m)], check=True,
                             capture_output=True, text=True).stdout
        objs = json.loads(out)["objects"]
        o = max(objs, key=lambda o: o["num_points"]) if objs else {}
        got = (o.get("primitive") or {}).get("type", "none")
        row[m] = (got, o)
        if got != truth:
            wrong[m] += 1
    o = row["compare"][1]
    expl = ", ".join("%s %.2f" % kv for kv in (o.get("explained") or {}).items())
    desc = "%s %s" % (truth, {k: v for k, v in obj.items() if k not in ("type", "position")})
    mark = lambda m: row[m][0] if row[m][0] == truth else "**%s**" % row[m][0]
    delta = o.get("delta")
    print("| %s | %.3f | %s | %s | %s | %s |" % (desc, float("nan") if delta is None else delta,
          o.get("band", "-"), mark("paper"), mark("compare"), expl))
print()
for m in methods:
    print("wrong class, method %s: %d of %d" % (m, wrong[m], len(objects)))
