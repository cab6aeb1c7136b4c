"""scripts/bench.py rays: rendeq's ray rate as a share of Embree's raw single-ray traversal of the same
rays (docs/speed.md, "Ray-rate share").

For --scene (default scenes/cornell-box.json; its own resolution, 256x256 for the Cornell box), --spp
(default 64), --threads (default 2) and the default settings, --runs times (default 5), interleaved
(render, probe, render, probe, ...), so a drift of the shared machine's load hits both alike:
  - rendeq: `rendeq render SCENE --spp N --threads T --stats s.json`; its rays/s is the stats'
    rays_per_second (rays.total over "seconds", the render loop);
  - the probe (bench/ray_probe.cpp, target ray_probe, built next to --bin, or --probe): the render's
    RTCScene loaded by rendeq's loader, path-like rays with the render's structure and its per-path
    counts (extension and shadow rays per path from the warm-up render's stats, passed as --extension,
    --shadow), generated untimed, then only rtcIntersect1 / rtcOccluded1 timed over the stored rays in
    path order on --threads threads (oneTBB). Its header comment says where those rays differ from the
    render's.
Reported: medians over the runs of rendeq's rays/s and paths/s, the probe's rays/s (all rays in path
order; intersection and occlusion rays alone), the median of the per-run ratios rendeq / probe (the
share of raw traversal speed that rendeq reaches: the rest is shading, sampling, hit reconstruction,
the film), and the probe's limit for rendeq's exact mix from the separate rates
(n_total / (n_intersect / r_intersect + n_shadow / r_shadow)).
"""
import json, os, statistics, subprocess, sys, tempfile


def probe_binary(bin_path):
    """build/ray_probe next to the rendeq binary, built on request."""
    build = os.path.dirname(bin_path)
    subprocess.run(["cmake", "--build", build, "--target", "ray_probe"], check=True, stdout=subprocess.DEVNULL)
    return os.path.join(build, "ray_probe")


def run_probe(probe, scene, ext, shadow, threads, probe_spp):
    out = subprocess.run([probe, scene, "--extension", f"{ext:.6f}", "--shadow", f"{shadow:.6f}",
                          "--threads", str(threads), "--spp", str(probe_spp)],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def rays(args, mod, binary):
    scene = os.path.abspath(args.scene)
    probe = os.path.abspath(args.probe) if args.probe else probe_binary(binary)
    extra = ["--spp", str(args.spp), "--threads", str(args.threads)]
    mod.BIN = binary
    with tempfile.TemporaryDirectory() as tmp:
        warm = mod.run(scene, extra, tmp)  # warm-up; its counts fix the probe's ray mix
        n = warm["paths"]
        ext, sh = warm["rays"]["extension"] / n, warm["rays"]["shadow"] / n
        rs, ps = [], []
        for k in range(args.runs):
            rs.append(mod.run(scene, extra, tmp))
            ps.append(run_probe(probe, scene, ext, sh, args.threads, args.probe_spp))
            print(f"  run {k}: rendeq {rs[-1]['rays_per_second'] / 1e6:.2f} M rays/s, probe "
                  f"{ps[-1]['rays_per_second'] / 1e6:.2f} M rays/s", file=sys.stderr)
    med = statistics.median
    r_rps = [r["rays_per_second"] for r in rs]
    p_rps = [p["rays_per_second"] for p in ps]
    share = [a / b for a, b in zip(r_rps, p_rps)]
    ri = [p["intersect_rays_per_second"] for p in ps]
    ro = [p["occlusion_rays_per_second"] for p in ps]
    n_i, n_o = 1.0 + ext, sh  # rendeq's intersection (primary + extension) and occlusion rays per path
    limit = [(n_i + n_o) / (n_i / a + n_o / b) for a, b in zip(ri, ro)]
    p0 = ps[0]
    print(f"\n{os.path.relpath(scene)} {ps[0]['resolution'][0]}x{ps[0]['resolution'][1]}, {args.spp} spp, {args.threads} threads, "
          f"{args.runs} interleaved runs (medians; min - max)\n")
    print(f"rendeq rays per path: 1 primary, {ext:.3f} extension, {sh:.3f} shadow; the probe's: 1, "
          f"{p0['per_path']['extension']:.3f}, {p0['per_path']['shadow']:.3f} (survival {p0['survival']:.3f}; "
          f"{p0['rays'] / 1e6:.2f} M rays stored, {p0['spp']} spp)\n")
    print("| | rays/s | min – max |")
    print("| --- | --- | --- |")

    def row(name, v):
        print(f"| {name} | {med(v) / 1e6:.2f} M | {min(v) / 1e6:.2f} – {max(v) / 1e6:.2f} M |")
    row("rendeq render (stats rays_per_second)", r_rps)
    row("probe: all rays, path order", p_rps)
    row("probe: intersection rays alone (rtcIntersect1)", ri)
    row("probe: shadow rays alone (rtcOccluded1)", ro)
    row("probe: limit for rendeq's mix from the two", limit)
    pps = [r["paths_per_second"] for r in rs]
    print(f"\nrendeq paths/s {med(pps) / 1e6:.2f} M, render seconds {med(r['seconds'] for r in rs):.3f}")
    print(f"share: rendeq / probe rays/s, median of the paired ratios {med(share):.3f} "
          f"(min {min(share):.3f}, max {max(share):.3f}); against the mix limit "
          f"{med(a / b for a, b in zip(r_rps, limit)):.3f}")
