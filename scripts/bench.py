#!/usr/bin/python3
"""Timed CLI runs of rendeq: medians of paths/s and rays/s from the stats JSON.

  scripts/bench.py speed   [--runs 5]   Cornell box and the box with glass and GGX spheres, 256x256, 2 threads
                                        (the figures of docs/speed.md)
  scripts/bench.py effects [--runs 5]   planned vs general kernel for each effect-plan rule, same run
  scripts/bench.py mpi     [--runs 5]   1 -> 2 threads in one process against 1 -> 2 MPI ranks, same run
  scripts/bench.py sampling [--seeds 5] [--spp 64] [--max-spp 2048] [--scenes cornell-box,cornell-box-spheres]
                                        the sobol sampler against independent samples (below)
  scripts/bench.py mesh    [--runs 3] [--triangles 1,4]  big-mesh load + BVH build against tinyobjloader +
                                        Embree alone (scripts/bench_mesh.py)
  scripts/bench.py instances [--runs 3]  memory of 1,000 instances of a 100k-triangle mesh against one
                                        copy (scripts/bench_mesh.py)
  scripts/bench.py textures [--runs 7]  the textured Cornell box against the plain one, interleaved
                                        (docs/textures.md, "Speed")
  scripts/bench.py bdpt    [--seeds 3] [--variants path,bdpt] [--bdpt-spp 16,64,256] [--target 0.05] [--ref-dir DIR]
                                        time to 5 % relative RMSE and MSE x time, path against bdpt
                                        (scripts/bench_bdpt.py; docs/bdpt.md,
                                        "Measured: path against bdpt")
  scripts/bench.py rays    [--runs 5] [--scene scenes/cornell-box.json]  rendeq's rays/s against Embree's
                                        raw traversal of the same ray mix (bench/ray_probe.cpp), the share
                                        (scripts/bench_rays.py; docs/speed.md, "Ray-rate share")
  scripts/bench.py cycles  [--spp 64,512] [--seeds 2]  rendeq against Blender Cycles on the Cornell box:
                                        MSE x render time, equal-error speed-up, mean-value agreement check
                                        (scripts/bench_cycles.py, scripts/cycles_cornell.py; needs `blender`,
                                        not in install-deps.sh: apt-get install blender)

Every mode runs `--bin` (default build/rendeq).

sampling: for each scene (scenes/NAME.json, 256x256, 2 threads, estimator mis) and each sampler
(independent, sobol):
  1. error at a fixed sample count: --seeds renders of --spp samples (seeds 7000000 + k; never the
     references' seed 1000003), each measured with `rendeq compare IMAGE reference/NAME.exr --json`
     (overall.rel_rmse, overall.relmse). The reference is itself a Monte Carlo estimate (8192 spp): its
     noise adds to every measured MSE. When the reference has variance.R/G/B channels (the tracked ones
     do) their mean is subtracted from the MSE and their mean of v / (b^2 + 0.01) from the relMSE (as
     `rendeq converge` does; `compare` does not), read by the small EXR reader below (ZIP/ZIPS/none,
     float/half scanline files, as rendeq writes them; needs numpy). Without them the raw figures are
     reported, flagged "raw". Reported: relative RMSE as the RMS over the seeds and min - max; relMSE as
     the mean over the seeds and min - max; the median time per run (stats "seconds", the render loop).
  2. per-path cost: the ratio sobol / independent of seconds per path (1 / paths_per_second from the
     --stats JSON), median over runs paired at the same spp (the fixed-spp runs and the sweep below).
     The two samplers alternate run by run (A B, B A, ...), so a drift of the machine's load hits both
     alike.
  3. time to 2 % and 1 % relative RMSE: one render at each of 16, 32, ..., --max-spp samples (seeds
     8000000 + spp), the samplers interleaved; the (log time, log corrected relative RMSE) curve is
     interpolated linearly where it first crosses the target. If the sweep ends above the target the
     table says "not reached" and gives in parentheses ("~") the time extrapolated along the sweep's
     least-squares line of log error against log spp (its slope is in the table: -0.5 for plain Monte
     Carlo, steeper where the QMC points help), times the sweep's median seconds per sample. These are
     measured errors against the reference, not the renderer's own estimate (--target-error).
  The gain of sobol at equal error is (MSE_ind / MSE_sobol) * (t_ind / t_sobol) at --spp, and the same
  with relMSE (which weights dark pixels more).
  --sweep-samplers (default: every one of --samplers) restricts step 3 to those samplers, e.g. to
  measure sobol's time to 1 % without independent sampling's sweep to the same spp (its per-path cost
  then comes from the fixed-spp runs alone).
  --budget (minutes, default 14, 0: none) caps the whole run: a sweep step (predicted as twice the
  previous one) that would not fit in its scene's share of the time left is not started, and the table's
  "sweep" column shows where each sweep ended.
  The default run (2 scenes x 2 samplers x (5 x 64 + 16 + 32 + ... + 2048) spp at 256x256, about
  1.2e9 camera paths) takes 8 - 9 minutes on 2 idle cores at docs/speed.md's ~2.9 M paths/s; a smoke
  test: --seeds 2 --max-spp 256 (1.6e8 paths, about 1.5 minutes idle), or --scenes cornell-box.
"""
import argparse, json, math, os, statistics, struct, subprocess, sys, tempfile, time, zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "rendeq")


def run(scene, extra, tmp):
    stats = os.path.join(tmp, "stats.json")
    cmd = [BIN, "render", scene, "-q", "-o", os.path.join(tmp, "o.exr"), "--stats", stats] + extra
    subprocess.run(cmd, check=True)
    with open(stats) as f:
        return json.load(f)


def speed(args):
    """Paths/s and rays/s of the Cornell box and of the box with glass and GGX spheres (docs/speed.md)."""
    for name in ("cornell-box", "cornell-box-glass"):
        scene = os.path.join(ROOT, "scenes", name + ".json")
        with tempfile.TemporaryDirectory() as tmp:
            run(scene, ["--spp", "16", "--threads", "2"], tmp)  # warm-up
            rs = [run(scene, ["--spp", str(args.spp), "--threads", "2"], tmp) for _ in range(args.runs)]
        pps = [r["paths_per_second"] for r in rs]
        rps = [r["rays_per_second"] for r in rs]
        r0 = rs[0]["rays"]
        print(f"{name} 256x256, {args.spp} spp, 2 threads, {args.runs} runs")
        print(f"  paths/s  median {statistics.median(pps)/1e6:.2f} M  (min {min(pps)/1e6:.2f}, max {max(pps)/1e6:.2f})")
        print(f"  rays/s   median {statistics.median(rps)/1e6:.2f} M  (min {min(rps)/1e6:.2f}, max {max(rps)/1e6:.2f})")
        n = rs[0]["paths"]
        print(f"  rays per path: primary {r0['primary']/n:.2f}, extension {r0['extension']/n:.2f}, shadow {r0['shadow']/n:.2f}")


EFFECT_SCENES = [
    ("only delta lights -> no MIS", "scenes/effects/delta-lights.json"),
    ("one convex solid -> no shadow rays", "scenes/furnace.json"),
    ("nothing reflects -> depth 0, no NEE", "scenes/effects/black.json"),
    ("only mirrors -> no NEE", "scenes/effects/mirrors.json"),
    ("needs everything -> full kernel", "scenes/cornell-box-spheres.json"),
]


def effects(args):
    print(f"| rule | scene | planned kernel | planned s | general s | ratio general/planned |")
    print("| --- | --- | --- | --- | --- | --- |")
    with tempfile.TemporaryDirectory() as tmp:
        for name, rel in EFFECT_SCENES:
            scene = os.path.join(ROOT, rel)
            extra = ["--spp", str(args.spp), "--threads", "2"]
            run(scene, extra, tmp)
            p, g, ratios = [], [], []
            for _ in range(args.runs):  # interleaved, so drift hits both alike
                a = run(scene, extra, tmp)["seconds"]
                b = run(scene, extra + ["--kernel", "general"], tmp)["seconds"]
                p.append(a), g.append(b), ratios.append(b / a)
            kern = run(scene, extra, tmp)["effect_plan"]["kernel"]
            print(f"| {name} | {rel} | {kern} | {statistics.median(p):.3f} | {statistics.median(g):.3f} | "
                  f"{statistics.median(ratios):.2f} |")


def mpi(args):
    import shutil, time
    mpirun = shutil.which("mpirun")
    if not mpirun:
        sys.exit("mpirun not found (libopenmpi-dev / openmpi-bin)")
    scene = os.path.join(ROOT, "scenes", "cornell-box.json")
    base = [BIN, "render", scene, "-q", "--spp", str(args.spp)]
    mp = [mpirun, "--allow-run-as-root", "--oversubscribe", "--bind-to", "none"]
    configs = {
        "1 thread": base + ["--threads", "1"],
        "2 threads": base + ["--threads", "2"],
        "1 rank x 1 thread": mp + ["-np", "1"] + base + ["--threads", "1"],
        "2 ranks x 1 thread": mp + ["-np", "2"] + base + ["--threads", "1"],
    }
    times = {k: [] for k in configs}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.runs):  # interleaved, so drift hits every configuration alike
            for k, cmd in configs.items():
                t = time.perf_counter()
                subprocess.run(cmd + ["-o", os.path.join(tmp, "o.exr")], check=True)
                times[k].append(time.perf_counter() - t)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"Cornell box 256x256, {args.spp} spp, whole-process wall time, median of {args.runs}")
    for k, v in med.items():
        print(f"  {k:22s} {v:7.3f} s")
    print(f"  speed-up 1 -> 2 threads: {med['1 thread'] / med['2 threads']:.2f}")
    print(f"  speed-up 1 -> 2 ranks:   {med['1 rank x 1 thread'] / med['2 ranks x 1 thread']:.2f}")


def textures(args):
    plain = os.path.join(ROOT, "scenes", "cornell-box.json")
    tex = os.path.join(ROOT, "scenes", "cornell-box-textured.json")
    extra = ["--spp", str(args.spp), "--threads", "2"]
    with tempfile.TemporaryDirectory() as tmp:
        run(plain, extra, tmp), run(tex, extra, tmp)  # warm-up
        a, b, ratios, ray_ratios = [], [], [], []
        for _ in range(args.runs):  # interleaved, so drift hits both alike
            p = run(plain, extra, tmp)
            t = run(tex, extra, tmp)
            sp, st = p["seconds"] / p["paths"], t["seconds"] / t["paths"]
            a.append(sp), b.append(st), ratios.append(st / sp)
            ray_ratios.append(p["rays_per_second"] / t["rays_per_second"])
            rpp = [r["rays"]["extension"] / r["paths"] for r in (p, t)]
    print(f"Cornell box 256x256, {args.spp} spp, 2 threads, {args.runs} interleaved runs: seconds per path")
    print(f"  plain     median {statistics.median(a)*1e9:.0f} ns  (min {min(a)*1e9:.0f}, max {max(a)*1e9:.0f})")
    print(f"  textured  median {statistics.median(b)*1e9:.0f} ns  (min {min(b)*1e9:.0f}, max {max(b)*1e9:.0f})")
    print(f"  ratio textured/plain: median of the paired ratios {statistics.median(ratios):.3f} "
          f"(min {min(ratios):.3f}, max {max(ratios):.3f}); ratio of medians {statistics.median(b)/statistics.median(a):.3f}")
    print(f"  extension rays per path: plain {rpp[0]:.3f}, textured {rpp[1]:.3f} (equal means equal path lengths)")
    print(f"  seconds per ray textured/plain: median of the paired ratios {statistics.median(ray_ratios):.3f} "
          f"(min {min(ray_ratios):.3f}, max {max(ray_ratios):.3f})")


# --- sampling --------------------------------------------------------------------------------------

def read_exr(path):
    """The channels of a scanline OpenEXR file as {name: 2D numpy float64 array}. Handles what rendeq
    writes: compression NONE, ZIPS or ZIP, HALF or FLOAT channels, no subsampling, one part."""
    import numpy as np
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x76\x2f\x31\x01":
        raise ValueError("not an OpenEXR file")
    if struct.unpack_from("<I", data, 4)[0] & 0x1A00:  # tiled, deep or multi-part
        raise ValueError("not a single-part scanline file")
    pos, attrs = 8, {}
    while data[pos] != 0:
        end = data.index(b"\0", pos)
        name = data[pos:end].decode()
        end2 = data.index(b"\0", end + 1)
        typ = data[end + 1:end2].decode()
        size = struct.unpack_from("<i", data, end2 + 1)[0]
        attrs[name] = (typ, data[end2 + 5:end2 + 5 + size])
        pos = end2 + 5 + size
    pos += 1
    chans, raw = [], attrs["channels"][1]
    p = 0
    while raw[p] != 0:
        end = raw.index(b"\0", p)
        ptype, _, xs, ys = struct.unpack_from("<iB3xii", raw, end + 1)
        if (xs, ys) != (1, 1) or ptype not in (1, 2):
            raise ValueError("subsampled or UINT channel")
        chans.append((raw[p:end].decode(), ptype))
        p = end + 17
    comp = attrs["compression"][1][0]
    lines = {0: 1, 2: 1, 3: 16}.get(comp)
    if lines is None:
        raise ValueError(f"compression {comp} not supported")
    x0, y0, x1, y1 = struct.unpack("<iiii", attrs["dataWindow"][1])
    w, h = x1 - x0 + 1, y1 - y0 + 1
    nchunks = (h + lines - 1) // lines
    offsets = struct.unpack_from(f"<{nchunks}Q", data, pos)
    out = {n: np.zeros((h, w)) for n, _ in chans}
    for off in offsets:
        y, size = struct.unpack_from("<ii", data, off)
        chunk = data[off + 8:off + 8 + size]
        nl = min(lines, y1 - y + 1)
        expect = nl * w * sum(2 if t == 1 else 4 for _, t in chans)
        if comp != 0 and size < expect:
            t = np.frombuffer(zlib.decompress(chunk), np.uint8).astype(np.int64)
            t[1:] -= 128
            t = (np.cumsum(t) & 0xFF).astype(np.uint8)  # undo the predictor
            half = (len(t) + 1) // 2
            b = np.empty_like(t)
            b[0::2], b[1::2] = t[:half], t[half:]  # undo the byte split
            chunk = b.tobytes()
        q = 0
        for line in range(nl):
            for n, ptype in chans:
                dt, nb = ("<f2", 2) if ptype == 1 else ("<f4", 4)
                out[n][y - y0 + line] = np.frombuffer(chunk, dt, w, q)
                q += nb * w
    return out


def reference_noise(path):
    """(mean of the variance, mean of variance / (b^2 + 0.01), estimated relative RMSE) of a reference
    with variance.R/G/B channels, or None."""
    try:
        import numpy as np
        ch = read_exr(path)
        b = np.stack([ch[c] for c in "RGB"])
        v = np.stack([ch["variance." + c] for c in "RGB"])
    except (ImportError, KeyError, ValueError, OSError, zlib.error) as e:
        print(f"note: the reference's variance could not be read ({e}): errors are raw", file=sys.stderr)
        return None
    ok = np.isfinite(b) & np.isfinite(v)
    mv, mvrel = float(v[ok].mean()), float((v[ok] / (b[ok] ** 2 + 0.01)).mean())
    return mv, mvrel, math.sqrt(mv) / float(b[ok].mean())


def measure(img, ref, noise, tmp):
    """(relative RMSE, relMSE) of img against ref, the reference's noise removed when known."""
    js = os.path.join(tmp, "cmp.json")
    subprocess.run([BIN, "compare", img, ref, "--json", js, "-q"], check=True)
    with open(js) as f:
        o = json.load(f)["overall"]
    if noise is None:
        return o["rel_rmse"], o["relmse"]
    mv, mvrel, _ = noise
    return math.sqrt(max(0.0, o["mse"] - mv)) / o["mean_ref"], max(0.0, o["relmse"] - mvrel)


def fit_slope(curve):
    """Least-squares (slope, intercept) of log error against log spp over a sweep [(spp, seconds, error)]."""
    pts = [(math.log(n), math.log(e)) for n, _, e in curve if e > 0]
    if len(pts) < 2:
        return None
    mx, my = statistics.fmean(p[0] for p in pts), statistics.fmean(p[1] for p in pts)
    sxx = sum((x - mx) ** 2 for x, _ in pts)
    if sxx == 0:
        return None
    slope = sum((x - mx) * (y - my) for x, y in pts) / sxx
    return slope, my - slope * mx


def crossing(curve, target):
    """Seconds at which a sweep [(spp, seconds, error)] first falls to target, and how: "" interpolated
    on the (log seconds, log error) segment that crosses it, "<=" reached at the first point, "~" not
    reached: extrapolated along the fitted error-against-spp line, times the sweep's median seconds per
    sample (a fit against spp, not against time, so a change of the machine's load bends nothing), or
    None when there is no falling fit."""
    for i, (_, t, e) in enumerate(curve):
        if e <= target:
            if i == 0:
                return t, "<="
            (_, ta, ea), (_, tb, eb) = curve[i - 1], curve[i]
            f = (math.log(target) - math.log(ea)) / (math.log(eb) - math.log(ea))
            return math.exp(math.log(ta) + f * (math.log(tb) - math.log(ta))), ""
    fit = fit_slope(curve)
    if fit is None or fit[0] >= 0:
        return None, "~"
    spp = math.exp((math.log(target) - fit[1]) / fit[0])
    return spp * statistics.median(t / n for n, t, _ in curve), "~"


def fmt_time(t, how):
    if how == "-":
        return "- (not swept)"
    if how == "~":
        return "not reached" + (f" (~{t:.0f} s)" if t is not None else "")
    return f"{how}{t:.3g} s"


def variant_flags(v):
    """The render flags of a sampling variant: a sampler name, with '+adaptive' for --adaptive."""
    base, _, extra = v.partition("+")
    return ["--sampler", base] + (["--adaptive"] if extra == "adaptive" else [])


def sampling(args):
    samplers = [v.strip() for v in args.samplers.split(",") if v.strip()]
    if samplers[:2] != ["independent", "sobol"] or any(v not in ("sobol+adaptive", "independent+adaptive")
                                                       for v in samplers[2:]):
        sys.exit("--samplers: independent,sobol first, then optionally sobol+adaptive, independent+adaptive")
    swept = [v.strip() for v in args.sweep_samplers.split(",") if v.strip()] if args.sweep_samplers else samplers
    if any(v not in samplers for v in swept):
        sys.exit("--sweep-samplers: a subset of --samplers")
    names = [n.strip() for n in args.scenes.split(",") if n.strip()]
    res = ["--resolution", "256x256", "--threads", "2", "--estimator", "mis"]
    rows, gains = [], []
    deadline = time.monotonic() + args.budget * 60 if args.budget > 0 else math.inf
    with tempfile.TemporaryDirectory() as tmp:
        for idx, name in enumerate(names):
            scene = name if name.endswith(".json") else os.path.join(ROOT, "scenes", name + ".json")
            stem = os.path.splitext(os.path.basename(scene))[0]
            ref = os.path.join(ROOT, "reference", stem + ".exr")
            if not os.path.exists(ref):
                sys.exit(f"no reference {ref} for {scene}")
            noise = reference_noise(ref)
            img = os.path.join(tmp, "o.exr")  # what run() writes

            def one(sampler, spp, seed):
                st = run(scene, res + variant_flags(sampler) + ["--spp", str(spp), "--seed", str(seed)], tmp)
                return st, measure(img, ref, noise, tmp)

            run(scene, res + ["--spp", "4"], tmp)  # warm-up
            fixed = {s: [] for s in samplers}  # (stats, (rel_rmse, relmse))
            cost = []
            t_fixed = time.monotonic()
            for k in range(args.seeds):
                order = samplers if k % 2 == 0 else samplers[::-1]
                r = {s: one(s, args.spp, 7000000 + k) for s in order}
                for s in samplers:
                    fixed[s].append(r[s])
                    print(f"  {stem} {s:14s} {args.spp:5d} spp seed {k} {r[s][0]['seconds']:8.3f} s  "
                          f"rel RMSE {r[s][1][0]:.4g}  relMSE {r[s][1][1]:.4g}", file=sys.stderr)
                cost.append(r["independent"][0]["paths_per_second"] / r["sobol"][0]["paths_per_second"])
            t_fixed = time.monotonic() - t_fixed
            curve = {s: [] for s in samplers}
            spp, k, last, top = 16, 0, 0.0, 0
            while spp <= args.max_spp:
                # The budget: the next step (twice the last) must fit in this scene's share of the time left,
                # after the fixed-spp runs of the scenes still to come.
                later = len(names) - idx - 1
                share = (deadline - time.monotonic() - later * t_fixed) / (later + 1)
                if k > 0 and 2 * last > share:
                    print(f"  {stem}: the sweep stops at {top} spp (--budget)", file=sys.stderr)
                    break
                t_step = time.monotonic()
                order = swept if k % 2 == 0 else swept[::-1]
                r = {s: one(s, spp, 8000000 + spp) for s in order}
                for s in swept:
                    curve[s].append((spp, r[s][0]["seconds"], r[s][1][0]))
                    print(f"  {stem} {s:14s} {spp:5d} spp {r[s][0]['seconds']:8.3f} s  rel RMSE {r[s][1][0]:.4g}  "
                          f"relMSE {r[s][1][1]:.4g}", file=sys.stderr)
                if "independent" in r and "sobol" in r:
                    cost.append(r["independent"][0]["paths_per_second"] / r["sobol"][0]["paths_per_second"])
                last, top = time.monotonic() - t_step, spp
                spp, k = spp * 2, k + 1
            ratio = statistics.median(cost)
            summary = {}
            for s in samplers:
                e = [m[0] for _, m in fixed[s]]
                q = [m[1] for _, m in fixed[s]]
                t = statistics.median(st["seconds"] for st, _ in fixed[s])
                pps = statistics.median(st["paths_per_second"] for st, _ in fixed[s])
                rms = math.sqrt(statistics.fmean(x * x for x in e))
                summary[s] = (rms, statistics.fmean(q), t)
                fit = fit_slope(curve[s])
                rows.append((stem, s, top if curve[s] else 0, None if fit is None else fit[0], rms, min(e), max(e), statistics.fmean(q),
                             min(q), max(q), t, pps, ratio if s == "sobol" else None, crossing(curve[s], 0.02) if curve[s] else (None, "-"),
                             crossing(curve[s], 0.01) if curve[s] else (None, "-"), noise))
            ei, qi, ti = summary["independent"]
            for s in samplers[1:]:
                es, qs, ts = summary[s]
                gains.append((stem, s, (ei / es) ** 2, qi / qs, ti / ts, len(cost), noise))
    corr = "reference noise subtracted" if all(r[-1] for r in rows) else "raw: reference noise included"
    print(f"\nSamplers at 256x256, 2 threads, estimator mis; {args.spp} spp x {args.seeds} seeds; time to a target "
          f"from one render per spp at 16, 32, ... ({corr}; binary {os.path.relpath(BIN, ROOT)})\n")
    print(f"| scene | sampler | rel. RMSE at {args.spp} spp (RMS) | min – max | relMSE (mean) | min – max | "
          "time per run (median s) | paths/s | per-path cost sobol/independent | sweep | slope (log error / log spp) | "
          "time to 2 % | time to 1 % |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for (stem, s, top, slope, rms, emin, emax, q, qmin, qmax, t, pps, ratio, c2, c1, noise) in rows:
        print(f"| {stem} | {s} | {rms:.4f} | {emin:.4f} – {emax:.4f} | {q:.4g} | {qmin:.4g} – {qmax:.4g} | {t:.3f} | "
              f"{pps / 1e6:.2f} M | {'(baseline)' if s == 'independent' else '-' if ratio is None else f'{ratio:.3f}'} | {f'16–{top} spp' if top else '-'} | "
              f"{'-' if slope is None else f'{slope:.3f}'} | {fmt_time(*c2)} | {fmt_time(*c1)} |")
    print()
    for stem, s, mse, rel, tr, n, noise in gains:
        ref = f" The reference's own estimated relative RMSE: {noise[2]:.4f}." if noise else ""
        print(f"- {stem}, at {args.spp} spp, independent / {s}: MSE {mse:.2f}x, relMSE {rel:.2f}x; with the median time "
              f"per run {s} reaches equal error in 1/{mse * tr:.2f} of the time (relMSE: 1/{rel * tr:.2f}).{ref}")


ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("what", choices=["speed", "effects", "mpi", "sampling", "mesh", "instances", "textures", "bdpt",
                               "rays", "cycles"])
ap.add_argument("--runs", type=int, default=5)
ap.add_argument("--spp", default=None, help="samples per pixel (default 64; cycles: a list, default 64,512)")
ap.add_argument("--bin", default=BIN, help="the rendeq binary (default: build/rendeq)")
ap.add_argument("--seeds", type=int, default=None, help="sampling: seeds per sampler at --spp (default 5); cycles: "
                "seeds per renderer and spp (default 2)")
ap.add_argument("--max-spp", type=int, default=2048, help="sampling: top of the 16, 32, ... sweep")
ap.add_argument("--sweep-samplers", default="", help="sampling: the samplers of the sweep (default: all of --samplers)")
ap.add_argument("--budget", type=float, default=14,
                help="sampling: minutes; a sweep step that would not fit is not started (0: no limit)")
ap.add_argument("--samplers", default="independent,sobol,sobol+adaptive",
                help="sampling: the variants, independent,sobol first; sobol+adaptive adds --adaptive")
ap.add_argument("--triangles", default="2", help="mesh: comma-separated sizes in millions of triangles")
ap.add_argument("--probe", default="", help="mesh, rays: the probe binary (default: built next to --bin)")
ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "cornell-box.json"), help="rays, cycles: the scene")
ap.add_argument("--threads", type=int, default=2, help="rays, cycles: render threads")
ap.add_argument("--probe-spp", type=int, default=8, help="rays: samples per pixel of the probe's stored rays")
ap.add_argument("--blender", default="blender", help="cycles: the Blender binary")
ap.add_argument("--check-spp", type=int, default=256, help="cycles: spp of the 128x128 mean-value agreement check")
ap.add_argument("--scenes", default="cornell-box,cornell-box-spheres",
                help="sampling: comma-separated scene names (scenes/NAME.json, reference/NAME.exr) or paths")
ap.add_argument("--variants", default="path,bdpt", help="bdpt: INTEGRATOR[@BINARY],... (the first is the baseline)")
ap.add_argument("--bdpt-spp", default="16,64,256", help="bdpt: the spp of the sweep")
ap.add_argument("--target", type=float, default=0.05, help="bdpt: the relative RMSE to reach")
ap.add_argument("--ref-dir", default="", help="bdpt: the references' directory (default: reference/), e.g. new ones not yet committed")
a = ap.parse_args()
BIN = os.path.abspath(a.bin)
if a.what == "cycles":
    a.spp = [int(x) for x in (a.spp or "64,512").split(",")]
    a.seeds = 2 if a.seeds is None else a.seeds
else:
    a.spp = int(a.spp or 64)
    a.seeds = 5 if a.seeds is None else a.seeds
if a.what == "sampling" and (a.seeds < 1 or a.max_spp < 16):
    ap.error("--seeds must be at least 1 and --max-spp at least 16")
if a.what in ("mesh", "instances"):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bench_mesh
    (bench_mesh.mesh if a.what == "mesh" else bench_mesh.instances)(a, BIN)
elif a.what in ("rays", "cycles"):
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    if a.what == "rays":
        import bench_rays
        bench_rays.rays(a, sys.modules[__name__], BIN)
    else:
        import bench_cycles
        bench_cycles.cycles(a, sys.modules[__name__], BIN)
elif a.what == "bdpt":
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import bench_bdpt
    bench_bdpt.bdpt(a, sys.modules[__name__], BIN)
else:
    {"speed": speed, "effects": effects, "mpi": mpi, "sampling": sampling, "textures": textures}[a.what](a)
