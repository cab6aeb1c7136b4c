"""scripts/bench.py cycles: rendeq against Blender Cycles at equal error on the Cornell box (docs/speed.md,
"Against Cycles"). Optional: needs `blender` on the PATH (or --blender; Debian 12: `apt-get install -y
blender`, Blender 3.4, not in scripts/install-deps.sh); skipped with a message without it.

Both render --scene (default scenes/cornell-box.json, 256x256) at each spp of --spp (default 64,512) with
--seeds seeds (default 2) on --threads threads (default 2), interleaved (rendeq, Cycles, then Cycles,
rendeq, ...), so a drift of the shared machine's load hits both alike:
  - rendeq: `rendeq render SCENE --spp N --threads T --seed 9100000+k`, its defaults otherwise; time:
    the stats' "seconds" (the render loop, no start-up, no scene load);
  - Cycles: `blender -b --factory-startup --python scripts/cycles_cornell.py -- --scene SCENE --spp N
    --threads T --seed k+1 --out X.exr` (the same scene built from the JSON, CPU, box filter, no adaptive
    sampling, no denoising, no clamping, 1024 bounces, Standard view, linear float EXR: its docstring);
    time: bpy.ops.render.render() alone, timed inside Blender (no Blender start-up, no scene build, no EXR
    write; Cycles' sync and BVH build included, milliseconds here).
Each image is measured against reference/NAME.exr with `rendeq compare --json`; the reference's own
noise (its mean variance channel, bench.py reference_noise; needs numpy, else the figures are raw) is
subtracted from the MSE. Reported per renderer and spp: mean MSE over the seeds, median time, MSE x time,
and the ratio Cycles MSE x time / rendeq MSE x time: how many times longer Cycles takes to reach rendeq's
error (both errors fall as 1/time at fixed per-sample cost).

Radiometric agreement (the two must agree in expectation, or the MSE compares different images): each
image's mean per channel against the reference's (rendeq's own 8192-spp image), averaged over the
renders, with its standard error from the images' MSE (MSE / pixels per image, the pixels independent);
and, unless --check-spp 0, a separate 128x128 render of both at --check-spp (default 256) whose means
per channel are compared directly (standard error from their mutual MSE).
"""
import json, math, os, shutil, statistics, subprocess, sys, tempfile

CHANNELS = "RGB"


def compare(binary, img, ref, tmp):
    js = os.path.join(tmp, "cmp.json")
    subprocess.run([binary, "compare", img, ref, "--json", js, "-q"], check=True)
    with open(js) as f:
        return json.load(f)


def run_cycles(blender, script, scene, spp, seed, threads, out, res=None):
    cmd = [blender, "-b", "--factory-startup", "--python", script, "--", "--scene", scene, "--spp", str(spp),
           "--threads", str(threads), "--seed", str(seed), "--out", out] + (["--resolution", res] if res else [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    for line in p.stdout.splitlines():
        if line.startswith("CYCLES_JSON "):
            return json.loads(line[len("CYCLES_JSON "):])
    sys.exit(f"cycles: blender failed (exit {p.returncode}):\n{p.stdout[-2000:]}\n{p.stderr[-2000:]}")


def run_rendeq(binary, scene, spp, seed, threads, out, tmp, res=None):
    stats = os.path.join(tmp, "stats.json")
    subprocess.run([binary, "render", scene, "-q", "-o", out, "--stats", stats, "--spp", str(spp), "--threads",
                    str(threads), "--seed", str(seed)] + (["--resolution", res] if res else []), check=True)
    with open(stats) as f:
        return json.load(f)


def agreement_check(args, binary, blender, script, scene, tmp):
    """Means per channel of a small render of both, Cycles / rendeq, with the ratio's standard error."""
    res, spp = "128x128", args.check_spp
    a, b = os.path.join(tmp, "check_cy.exr"), os.path.join(tmp, "check_rq.exr")
    run_cycles(blender, script, scene, spp, 7, args.threads, a, res)
    run_rendeq(binary, scene, spp, 9200000, args.threads, b, tmp, res)
    ch = compare(binary, a, b, tmp)["channels"]
    out = []
    for c in CHANNELS:
        n = ch[c]["count"]
        out.append((c, ch[c]["mean"], ch[c]["mean_ref"], math.sqrt(ch[c]["mse"] / n) / ch[c]["mean_ref"]))
    print(f"\nagreement check, {res}, {spp} spp, one render each: mean per channel, Cycles / rendeq "
          f"(± 1 standard error of the ratio, from their mutual MSE)")
    for c, m, r, se in out:
        print(f"  {c}: Cycles {m:.5f}, rendeq {r:.5f}, ratio {m / r:.4f} ± {se:.4f}")


def cycles(args, mod, binary):
    blender = shutil.which(args.blender)
    if not blender:
        print(f"cycles: skipped: no `{args.blender}` found. Blender is optional and not in install-deps.sh; "
              "install it with `apt-get install -y blender` (Debian 12: Blender 3.4), or pass --blender PATH.")
        return
    script = os.path.join(mod.ROOT, "scripts", "cycles_cornell.py")
    scene = os.path.abspath(args.scene)
    stem = os.path.splitext(os.path.basename(scene))[0]
    ref = os.path.join(mod.ROOT, "reference", stem + ".exr")
    if not os.path.exists(ref):
        sys.exit(f"cycles: no reference {ref}")
    noise = mod.reference_noise(ref)
    mv = noise[0] if noise else 0.0
    rows = {}  # (renderer, spp) -> [(seconds, mse, {channel: (mean, mean_ref, mse, count)})]
    with tempfile.TemporaryDirectory() as tmp:
        img = os.path.join(tmp, "img.exr")
        run_rendeq(binary, scene, 4, 1, args.threads, img, tmp)  # warm-up (page cache)
        run_cycles(blender, script, scene, 4, 1, args.threads, img)
        k = 0
        for spp in args.spp:
            for s in range(args.seeds):
                order = ("rendeq", "cycles") if k % 2 == 0 else ("cycles", "rendeq")
                k += 1
                for who in order:
                    if who == "rendeq":
                        t = run_rendeq(binary, scene, spp, 9100000 + s, args.threads, img, tmp)["seconds"]
                    else:
                        t = run_cycles(blender, script, scene, spp, s + 1, args.threads, img)["render_seconds"]
                    cmp = compare(binary, img, ref, tmp)
                    mse = max(0.0, cmp["overall"]["mse"] - mv)
                    chans = {c: (cmp["channels"][c]["mean"], cmp["channels"][c]["mean_ref"], cmp["channels"][c]["mse"],
                                 cmp["channels"][c]["count"]) for c in CHANNELS}
                    rows.setdefault((who, spp), []).append((t, mse, chans))
                    print(f"  {who:6s} {spp:5d} spp seed {s}: {t:8.3f} s  MSE {mse:.4g}  rel. RMSE "
                          f"{math.sqrt(mse) / cmp['overall']['mean_ref']:.4f}", file=sys.stderr)
        if args.check_spp > 0:
            agreement_check(args, binary, blender, script, scene, tmp)
    med, mean = statistics.median, statistics.fmean
    print(f"\n{stem}, {args.threads} threads, seeds {args.seeds}; MSE against reference/{stem}.exr "
          f"({'its own noise subtracted' if noise else 'raw: the reference noise included (no numpy)'}); "
          "time: the render alone (rendeq: stats seconds; Cycles: bpy.ops.render.render())\n")
    print("| renderer | spp | MSE (mean) | rel. RMSE | render s (median) | MSE x s | Cycles / rendeq MSE x s |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    mref = None
    for spp in args.spp:
        prod = {}
        for who in ("rendeq", "cycles"):
            r = rows[(who, spp)]
            mse, t = mean(x[1] for x in r), med(x[0] for x in r)
            mref = mean(x[2]["R"][1] + x[2]["G"][1] + x[2]["B"][1] for x in r) / 3
            prod[who] = mse * t
            ratio = f"{prod['cycles'] / prod['rendeq']:.2f}" if who == "cycles" and prod["rendeq"] > 0 else "-"
            print(f"| {who} | {spp} | {mse:.4g} | {math.sqrt(mse) / mref:.4f} | {t:.3f} | {prod[who]:.4g} | {ratio} |")
    print("\nthe ratio is the equal-error speed-up of rendeq over Cycles (Cycles' time to rendeq's MSE over "
          "rendeq's time)")
    print("\nmean per channel over every render at every spp, against the reference's (± 1 standard error):")
    for who in ("rendeq", "cycles"):
        r = [x[2] for spp in args.spp for x in rows[(who, spp)]]
        parts = []
        for c in CHANNELS:
            m, mr = mean(x[c][0] for x in r), r[0][c][1]
            se = math.sqrt(sum(x[c][2] / x[c][3] for x in r)) / len(r) / mr
            parts.append(f"{c} {m / mr:.4f} ± {se:.4f}")
        print(f"  {who:6s} / reference: " + ", ".join(parts))
