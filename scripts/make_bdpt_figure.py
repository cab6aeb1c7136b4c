#!/usr/bin/python3
"""The figures of bdpt in README.md and docs/bdpt.md, "Measured: path against bdpt".

--figure equal-time (docs/figures/bdpt-equal-time.png): the box with spheres at equal time, path | bdpt |
lighttrace. Each integrator renders scenes/cornell-box-spheres.json (256x256, 2 threads, seed 1, sobol) for
--seconds of render loop (`rendeq render --time`), one after the other; their tonemapped PNG previews
are put side by side (matplotlib, Agg), each titled with its integrator, sample count and relative
RMSE against reference/cornell-box-spheres.exr (`rendeq compare --json`, overall; raw, the reference's
own noise included). The machine is shared, so the sample counts vary from run to run.

--figure mirror (docs/figures/bdpt-point-light-mirror.png): scenes/point-light-mirror.json, the point
light under a mirror ceiling (the mirror-image oracle of tests/test_bdpt.cpp), path | bdpt at --spp
samples each (default 256; --max-depth 2 as the oracle, 128x128, 2 threads, seed 1, sobol, PNG exposure
-1 stop): the path
tracer renders the direct light alone, bdpt the floor lit by the light's mirror image too.

  scripts/make_bdpt_figure.py [--figure equal-time|mirror] [--bin build/rendeq] [--seconds 10] [--spp 256] [-o PNG]
"""
import argparse, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INTEGRATORS = ["path", "bdpt", "lighttrace"]


def render(binary, integ, scene, ref, budget, tmp):
    """The PNG preview, spp, render seconds and rel. RMSE against `ref` (None: not measured)."""
    exr, png, stats, cmp = (os.path.join(tmp, integ + ext) for ext in (".exr", ".png", ".json", "-cmp.json"))
    subprocess.run([binary, "render", scene, "-q", "--integrator", integ, "--threads", "2", "--seed", "1",
                    "--sampler", "sobol", "-o", exr, "--png", png, "--stats", stats] + budget, check=True)
    with open(stats) as f:
        st = json.load(f)
    rel = None
    if ref:
        subprocess.run([binary, "compare", exr, ref, "--json", cmp, "-q"], check=True)
        with open(cmp) as f:
            rel = json.load(f)["overall"]["rel_rmse"]
    return png, st["spp"], st["seconds"], rel


def figure_setup(a):
    """(integrators, scene, reference, render options, title, default output) of --figure."""
    if a.figure == "mirror":
        return (["path", "bdpt"], os.path.join(ROOT, "scenes", "point-light-mirror.json"), None,
                ["--spp", str(a.spp), "--max-depth", "2", "--exposure", "-1"],
                f"point light under a mirror ceiling, {a.spp} spp each, depth 2 (128x128)",
                os.path.join(ROOT, "docs", "figures", "bdpt-point-light-mirror.png"))
    return (INTEGRATORS, os.path.join(ROOT, "scenes", "cornell-box-spheres.json"),
            os.path.join(ROOT, "reference", "cornell-box-spheres.exr"), ["--time", str(a.seconds)],
            f"box with spheres, {a.seconds:g} s of wall time each (256x256, 2 threads, seed 1)",
            os.path.join(ROOT, "docs", "figures", "bdpt-equal-time.png"))


def caption(integ, spp, secs, rel, figure):
    if figure == "mirror":
        what = {"path": "direct light only", "bdpt": "direct + mirror image"}[integ]
        return f"{integ}: {what}"
    return f"{integ}: {spp} spp, rel. RMSE {rel:.3f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--figure", choices=["equal-time", "mirror"], default="equal-time")
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "rendeq"))
    ap.add_argument("--seconds", type=float, default=10, help="equal-time: the render time of each")
    ap.add_argument("--spp", type=int, default=256, help="mirror: the samples of each")
    ap.add_argument("-o", default=None, help="the PNG (default: docs/figures/, by --figure)")
    a = ap.parse_args()
    integrators, scene, ref, budget, title, default_out = figure_setup(a)
    out = a.o or default_out
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with tempfile.TemporaryDirectory() as tmp:
        shots = [(i,) + render(os.path.abspath(a.bin), i, scene, ref, budget, tmp) for i in integrators]
        fig, axes = plt.subplots(1, len(shots), figsize=(3 * len(shots), 3.35), dpi=100)
        for ax, (integ, png, spp, secs, rel) in zip(axes, shots):
            ax.imshow(plt.imread(png), interpolation="nearest")
            ax.set_title(caption(integ, spp, secs, rel, a.figure), fontsize=9)
            ax.axis("off")
            print(f"{integ}: {spp} spp in {secs:.2f} s" + (f", rel. RMSE {rel:.4f}" if rel is not None else ""),
                  file=sys.stderr)
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
        fig.savefig(out)
    print(out)


if __name__ == "__main__":
    main()
