"""scripts/bench.py bdpt: path against bdpt at equal error (issue 16's targets; docs/bdpt.md,
"Measured: path against bdpt").

For each scene of --scenes (scenes/NAME.json against reference/NAME.exr; 256x256, 2 threads, sampler
sobol for every variant) and each seed k of --seeds (seeds 9000000 + k, never the references' seed):
every variant of --variants ("INTEGRATOR" or "INTEGRATOR@BINARY", default path,bdpt; a binary other
than --bin lets two builds be measured against each other) renders at --bdpt-spp samples (default
16,64,256), each step of all variants interleaved and their order alternating from step to step
(A B, B A, ...), so a drift of the shared machine's load hits all alike. A variant stops its sweep at
the first spp whose error is at or below --target (default 0.05). Each image is measured with
`rendeq compare IMAGE reference/NAME.exr --json` (--ref-dir: another directory's NAME.exr, e.g. one
of make-references.sh's OUT= renders before it is committed) with the reference's own noise removed, as the
sampling mode does (bench.py's measure and reference_noise): relative RMSE = sqrt(MSE - mean
reference variance) / mean(reference). The time is the CPU time (user + system) of the render
process, not its wall time: on a machine shared with other jobs the wall time of a 2-thread render
varies by 1.5x from run to run, the work it does much less (scene load and BVH build are included;
they take milliseconds here).

Reported per scene and variant (medians over the seeds):
  - time to --target relative RMSE: bench.py's crossing (interpolated on the log-log segment that
    crosses it; "~": extrapolated along the fitted error-against-spp line when the sweep ends above it);
  - the paired ratio of those times, each variant against the first (median over the seeds);
  - MSE x time against the first variant at the largest spp both rendered (the time for equal error is
    proportional to it when the error falls as 1/sqrt(time)), and the same with relMSE.
"""
import math, os, resource, statistics, sys, tempfile


def cpu_run(mod, scene, extra, tmp):
    """bench.run, and the CPU seconds (user + system) of the render process."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    st = mod.run(scene, extra, tmp)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return st, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def parse_variants(spec, default_bin):
    out = []
    for v in (x.strip() for x in spec.split(",") if x.strip()):
        integ, _, b = v.partition("@")
        out.append((v, integ, os.path.abspath(b) if b else default_bin))
    if len(out) < 2:
        sys.exit("--variants: at least two, e.g. path,bdpt or bdpt@build-old/rendeq,bdpt")
    return out


def sweep_seed(mod, scene, ref, noise, variants, spps, target, seed, tmp):
    """{variant: [(spp, seconds, rel_rmse, relmse)]} for one seed, the variants interleaved per step."""
    img = os.path.join(tmp, "o.exr")  # what bench.run writes
    res = ["--resolution", "256x256", "--threads", "2", "--sampler", "sobol", "--seed", str(seed)]
    curves = {name: [] for name, _, _ in variants}
    done = set()
    for k, spp in enumerate(spps):
        order = variants if k % 2 == 0 else variants[::-1]
        for name, integ, binary in order:
            if name in done:
                continue
            mod.BIN = binary
            st, cpu = cpu_run(mod, scene, res + ["--integrator", integ, "--spp", str(spp)], tmp)
            e, q = mod.measure(img, ref, noise, tmp)
            curves[name].append((spp, cpu, e, q))
            print(f"  {os.path.basename(scene)} seed {seed} {name:12s} {spp:5d} spp {cpu:8.2f} CPU s ({st['seconds']:.2f} s)  "
                  f"rel RMSE {e:.4f}  relMSE {q:.4g}", file=sys.stderr)
            if e <= target:
                done.add(name)
    return curves


def bdpt(args, mod, default_bin):
    variants = parse_variants(args.variants, default_bin)
    spps = [int(x) for x in args.bdpt_spp.split(",")]
    names = [n.strip() for n in args.scenes.split(",") if n.strip()]
    base = variants[0][0]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in names:
            scene = name if name.endswith(".json") else os.path.join(mod.ROOT, "scenes", name + ".json")
            stem = os.path.splitext(os.path.basename(scene))[0]
            ref = os.path.join(args.ref_dir or os.path.join(mod.ROOT, "reference"), stem + ".exr")
            noise = mod.reference_noise(ref)
            for _, integ, binary in variants:  # warm-up (page cache, scene load)
                mod.BIN = binary
                mod.run(scene, ["--integrator", integ, "--spp", "1", "--threads", "2"], tmp)
            per = {v[0]: {"t": [], "how": [], "ratio": [], "mse_t": [], "rel_t": [], "spp": [], "sps": []}
                   for v in variants}
            for k in range(args.seeds):
                c = sweep_seed(mod, scene, ref, noise, variants, spps, args.target, 9000000 + k, tmp)
                cross = {v: mod.crossing([(n, t, e) for n, t, e, _ in c[v]], args.target) for v in c}
                for v in c:
                    p = per[v]
                    p["t"].append(cross[v][0]), p["how"].append(cross[v][1])
                    p["sps"].append(statistics.median(t / n for n, t, _, _ in c[v]))
                    if cross[v][0] and cross[base][0]:
                        p["ratio"].append(cross[v][0] / cross[base][0])
                    common = [n for n, *_ in c[v] if n in {m for m, *_ in c[base]}]
                    if common:
                        n = max(common)
                        a = next(x for x in c[base] if x[0] == n)
                        b = next(x for x in c[v] if x[0] == n)
                        p["spp"].append(n)
                        p["mse_t"].append((b[2] ** 2 * b[1]) / (a[2] ** 2 * a[1]) if a[2] > 0 else math.nan)
                        p["rel_t"].append((b[3] * b[1]) / (a[3] * a[1]) if a[3] > 0 else math.nan)
            for v, _, _ in variants:
                rows.append((stem, v, per[v], noise))
    print(f"\n256x256, 2 threads, sobol; seeds {args.seeds}, sweep {args.bdpt_spp} spp (a variant stops at the first "
          f"spp at or below {args.target:.0%}); reference noise {'subtracted' if all(r[3] for r in rows) else 'NOT subtracted'}"
          f"{'; references from ' + args.ref_dir if args.ref_dir else ''}\n")
    print(f"| scene | variant | CPU ms per spp | time to {args.target:.0%} rel. RMSE (median s) | per seed | "
          f"ratio to {base} (median, min - max) | MSE x time / {base} | relMSE x time / {base} |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for stem, v, p, _ in rows:
        ts = [t for t in p["t"] if t]
        per_seed = ", ".join(mod.fmt_time(t, h) for t, h in zip(p["t"], p["how"]))
        r = p["ratio"]
        rs = f"{statistics.median(r):.2f} ({min(r):.2f} - {max(r):.2f})" if r and v != base else "-"
        mt = f"{statistics.median(p['mse_t']):.2f} (at {max(p['spp'])} spp)" if p["mse_t"] and v != base else "-"
        qt = f"{statistics.median(p['rel_t']):.2f}" if p["rel_t"] and v != base else "-"
        print(f"| {stem} | {v} | {statistics.median(p['sps']) * 1e3:.1f} | "
              f"{statistics.median(ts):.3g} | {per_seed} | {rs} | {mt} | {qt} |" if ts else
              f"| {stem} | {v} | {statistics.median(p['sps']) * 1e3:.1f} | - | {per_seed} | {rs} | {mt} | {qt} |")
    for stem, v, _, noise in rows[::len(variants)]:
        if noise:
            print(f"\n{stem}: the reference's own estimated relative RMSE {noise[2]:.4f}")
