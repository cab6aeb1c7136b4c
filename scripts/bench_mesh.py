"""scripts/bench.py mesh: big-mesh load + BVH build against tinyobjloader + Embree alone (docs/speed.md,
"Big meshes").

For each size in --triangles (millions, default 2) a UV sphere with per-vertex normals is written as an
OBJ file into a temporary directory (generated here, never shipped), then, --runs times and interleaved
so that a drift of the machine's load hits both alike:
  - the probe (bench/mesh_probe.cpp, target mesh_probe, built next to --bin, or --probe): tinyobjloader
    parses the file and Embree builds its BVH with rendeq's settings, nothing else;
  - `rendeq render SCENE --spp 1 --resolution 16x16 --threads 2`: load, checks, BVH build and a 256-path
    render (negligible next to the load).
Each is timed as a whole process (wall time; peak resident memory from wait4's ru_maxrss). Reported:
medians, the median of the per-run ratios rendeq / probe, rendeq's peak bytes per triangle, the stats
JSON's load and build seconds when it has them, and paths/s of 256x256, 16-spp renders per size (median of 3).
"""
import json, os, statistics, subprocess, sys, tempfile, time


def write_sphere(path, tris):
    """A UV sphere of about `tris` triangles (two pole fans and quad bands), unit radius, normal = position."""
    import math
    slices = max(3, int(round(math.sqrt(tris / 2))))
    stacks = max(2, int(round(tris / (2 * slices))) + 1)
    with open(path, "w") as f:
        f.write("# UV sphere, %d slices x %d stacks (scripts/bench_mesh.py)\n" % (slices, stacks))
        rings = []  # the vertices without the poles, ring by ring
        for i in range(1, stacks):
            th = math.pi * i / stacks
            st, ct = math.sin(th), math.cos(th)
            rings.append([(st * math.cos(2 * math.pi * j / slices), ct, st * math.sin(2 * math.pi * j / slices))
                          for j in range(slices)])
        pts = [(0.0, 1.0, 0.0)] + [p for r in rings for p in r] + [(0.0, -1.0, 0.0)]
        for key in ("v", "vn"):
            f.write("%s %.7f %.7f %.7f\n" % (key, 0.0, 1.0, 0.0))
            for r in rings:
                f.write("".join("%s %.7f %.7f %.7f\n" % (key, x, y, z) for x, y, z in r))
            f.write("%s %.7f %.7f %.7f\n" % (key, 0.0, -1.0, 0.0))
        n = 2 + len(rings) * slices
        def v(i, j): return 2 + (i * slices) + (j % slices)  # 1-based index of ring i, slice j
        def face(a, b, c): return "f %d//%d %d//%d %d//%d\n" % (a, a, b, b, c, c)
        f.write("".join(face(1, v(0, j + 1), v(0, j)) for j in range(slices)))
        for i in range(stacks - 2):  # one band at a time: the script's own memory stays small
            f.write("".join(face(v(i, j), v(i, j + 1), v(i + 1, j + 1)) + face(v(i, j), v(i + 1, j + 1), v(i + 1, j))
                            for j in range(slices)))
        f.write("".join(face(n, v(stacks - 2, j), v(stacks - 2, j + 1)) for j in range(slices)))
    return 2 * slices * (stacks - 1)


def timed(cmd):
    """(wall seconds, peak RSS bytes, stdout) of one process."""
    t = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE)
    out = p.stdout.read()
    _, status, ru = os.wait4(p.pid, 0)
    dt = time.perf_counter() - t
    p.returncode = os.waitstatus_to_exitcode(status)
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}")
    return dt, ru.ru_maxrss * 1024, out


def probe_binary(bin_path):
    build = os.path.dirname(bin_path)
    probe = os.path.join(build, "mesh_probe")
    subprocess.run(["cmake", "--build", build, "--target", "mesh_probe"], check=True, stdout=subprocess.DEVNULL)
    return probe


def scene_json(path, obj, res):
    with open(path, "w") as f:
        json.dump({"camera": {"position": [0, 0, 3], "look_at": [0, 0, 0], "fov": 45, "resolution": [res, res]},
                   "shapes": [{"type": "mesh", "file": obj}],
                   "lights": [{"type": "environment", "radiance": [1, 1, 1]}]}, f)


def one_size(binary, probe, mtris, runs, tmp):
    obj = os.path.join(tmp, "sphere.obj")
    t = time.perf_counter()
    # Written by a child process: a child's peak memory counts its parent's at the fork, so this
    # process stays small (ru_maxrss includes the memory before exec).
    out = subprocess.run([sys.executable, __file__, obj, str(int(mtris * 1e6))], check=True, stdout=subprocess.PIPE)
    ntri = int(out.stdout)
    print(f"  {ntri} triangles, {os.path.getsize(obj) / 1e6:.0f} MB OBJ (written in {time.perf_counter() - t:.0f} s)",
          file=sys.stderr)
    scene = os.path.join(tmp, "mesh.json")
    scene_json(scene, obj, 16)
    stats = os.path.join(tmp, "stats.json")
    rcmd = [binary, "render", scene, "-q", "--spp", "1", "--threads", "2", "-o", os.path.join(tmp, "o.exr"),
            "--stats", stats]
    pcmd = [probe, obj]
    timed(pcmd)  # warm the page cache
    P, R, loads, builds = [], [], [], []
    for _ in range(runs):
        P.append(timed(pcmd)[:2])
        R.append(timed(rcmd)[:2])
        with open(stats) as f:
            sc = json.load(f).get("scene_load", {})
        loads.append(sc.get("load_seconds", float("nan")))
        builds.append(sc.get("bvh_build_seconds", float("nan")))
    scene_json(scene, obj, 256)
    pps = []
    for _ in range(3):  # paths/s of the render loop alone (stats "paths_per_second"), median of 3
        subprocess.run([binary, "render", scene, "-q", "--spp", "16", "--threads", "2", "-o",
                        os.path.join(tmp, "o.exr"), "--stats", stats], check=True)
        with open(stats) as f:
            pps.append(json.load(f)["paths_per_second"])
    pps = statistics.median(pps)
    os.remove(obj)
    med = statistics.median
    return dict(tris=ntri, pt=med(p[0] for p in P), rt=med(r[0] for r in R),
                tratio=med(r[0] / p[0] for p, r in zip(P, R)), pm=med(p[1] for p in P), rm=med(r[1] for r in R),
                mratio=med(r[1] / p[1] for p, r in zip(P, R)), load=med(loads), build=med(builds), pps=pps,
                tmin=min(r[0] / p[0] for p, r in zip(P, R)), tmax=max(r[0] / p[0] for p, r in zip(P, R)))


def mesh(args, binary):
    probe = os.path.abspath(args.probe) if args.probe else probe_binary(binary)
    sizes = [float(s) for s in args.triangles.split(",")]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for m in sizes:
            print(f"{m:g} M triangles", file=sys.stderr)
            rows.append(one_size(binary, probe, m, args.runs, tmp))
    print(f"\nUV spheres with normals; {args.runs} runs each, interleaved with the probe; medians "
          f"(binary {binary})\n")
    print("| triangles | probe s | rendeq s | time rendeq/probe (min – max) | probe peak MB | rendeq peak MB | "
          "memory rendeq/probe | rendeq peak B/triangle | load s | build s | paths/s (256², 16 spp) |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        print(f"| {r['tris']:,} | {r['pt']:.2f} | {r['rt']:.2f} | {r['tratio']:.2f} ({r['tmin']:.2f} – {r['tmax']:.2f}) | "
              f"{r['pm'] / 1e6:.0f} | {r['rm'] / 1e6:.0f} | {r['mratio']:.2f} | {r['rm'] / r['tris']:.0f} | "
              f"{r['load']:.2f} | {r['build']:.2f} | {r['pps'] / 1e6:.2f} M |")


def instances(args, binary):
    """scripts/bench.py instances: 1,000 instances of a 100k-triangle mesh against one copy (docs/meshes.md,
    "Instances"): peak memory and wall time of `rendeq render` at 64x64, 1 spp, --runs times interleaved."""
    with tempfile.TemporaryDirectory() as tmp:
        obj = os.path.join(tmp, "sphere.obj")
        out = subprocess.run([sys.executable, __file__, obj, "100000"], check=True, stdout=subprocess.PIPE)
        ntri = int(out.stdout)
        cam = {"position": [0, 0, 40], "look_at": [0, 0, 0], "fov": 45, "resolution": [64, 64]}
        light = [{"type": "environment", "radiance": [1, 1, 1]}]
        one, many = os.path.join(tmp, "one.json"), os.path.join(tmp, "many.json")
        with open(one, "w") as f:
            json.dump({"camera": cam, "shapes": [{"type": "mesh", "file": obj, "name": "s"}], "lights": light}, f)
        grid = [{"type": "instance", "of": "s", "transform": {"translate": [3 * x - 13.5, 3 * y - 13.5, 3 * z - 13.5]}}
                for x in range(10) for y in range(10) for z in range(10)]
        with open(many, "w") as f:
            json.dump({"camera": cam, "shapes": [{"type": "mesh", "file": obj, "name": "s", "visible": False}] + grid,
                       "lights": light}, f)
        cmd = lambda s: [binary, "render", s, "-q", "--spp", "1", "--threads", "2", "-o", os.path.join(tmp, "o.exr")]
        timed(cmd(one))  # warm the page cache
        A, B = [], []
        for _ in range(args.runs):
            A.append(timed(cmd(one))[:2])
            B.append(timed(cmd(many))[:2])
    med = statistics.median
    print(f"\n{ntri:,}-triangle UV sphere with normals, 64x64, 1 spp; {args.runs} runs each, interleaved; medians "
          f"(binary {binary})\n")
    print("| scene | wall s | peak MB |\n| --- | --- | --- |")
    print(f"| one copy | {med(a[0] for a in A):.2f} | {med(a[1] for a in A) / 1e6:.1f} |")
    print(f"| hidden mesh + 1,000 instances | {med(b[0] for b in B):.2f} | {med(b[1] for b in B) / 1e6:.1f} |")
    print(f"\nmemory 1,000 instances / one copy: {med(b[1] / a[1] for a, b in zip(A, B)):.3f} (median of per-run ratios)")


if __name__ == "__main__":  # bench_mesh.py FILE TRIANGLES: writes the sphere, prints its triangle count
    print(write_sphere(sys.argv[1], int(sys.argv[2])))
