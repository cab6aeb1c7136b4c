#!/usr/bin/python3
"""docs/figures/bdpt-equal-time.png: the box with spheres at equal time, path | bdpt | lighttrace
(README.md; docs/bdpt.md, "Measured: path against bdpt").

Each integrator renders scenes/cornell-box-spheres.json (256x256, 2 threads, seed 1, sobol) for
--seconds of render loop (`rendeq render --time`), one after the other; their tonemapped PNG previews
are put side by side (matplotlib, Agg), each titled with its integrator, sample count and relative
RMSE against reference/cornell-box-spheres.exr (`rendeq compare --json`, overall; raw, the reference's
own noise included). The machine is shared, so the sample counts vary from run to run.

  scripts/make_bdpt_figure.py [--bin build/rendeq] [--seconds 10] [-o docs/figures/bdpt-equal-time.png]
"""
import argparse, json, os, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INTEGRATORS = ["path", "bdpt", "lighttrace"]


def render(binary, integ, seconds, tmp):
    scene = os.path.join(ROOT, "scenes", "cornell-box-spheres.json")
    ref = os.path.join(ROOT, "reference", "cornell-box-spheres.exr")
    exr, png, stats, cmp = (os.path.join(tmp, integ + ext) for ext in (".exr", ".png", ".json", "-cmp.json"))
    subprocess.run([binary, "render", scene, "-q", "--integrator", integ, "--time", str(seconds), "--threads", "2",
                    "--seed", "1", "--sampler", "sobol", "-o", exr, "--png", png, "--stats", stats], check=True)
    subprocess.run([binary, "compare", exr, ref, "--json", cmp, "-q"], check=True)
    with open(stats) as f:
        spp = json.load(f)["spp"]
    with open(cmp) as f:
        rel = json.load(f)["overall"]["rel_rmse"]
    return png, spp, rel


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "rendeq"))
    ap.add_argument("--seconds", type=float, default=10)
    ap.add_argument("-o", default=os.path.join(ROOT, "docs", "figures", "bdpt-equal-time.png"))
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with tempfile.TemporaryDirectory() as tmp:
        shots = [(i,) + render(os.path.abspath(a.bin), i, a.seconds, tmp) for i in INTEGRATORS]
        fig, axes = plt.subplots(1, len(shots), figsize=(3 * len(shots), 3.35), dpi=100)
        for ax, (integ, png, spp, rel) in zip(axes, shots):
            ax.imshow(plt.imread(png), interpolation="nearest")
            ax.set_title(f"{integ}: {spp} spp, rel. RMSE {rel:.3f}", fontsize=9)
            ax.axis("off")
            print(f"{integ}: {spp} spp in {a.seconds:g} s, rel. RMSE {rel:.4f}", file=sys.stderr)
        fig.suptitle(f"box with spheres, {a.seconds:g} s of wall time each (256x256, 2 threads, seed 1)", fontsize=10)
        fig.tight_layout()
        os.makedirs(os.path.dirname(os.path.abspath(a.o)), exist_ok=True)
        fig.savefig(a.o)
    print(a.o)


if __name__ == "__main__":
    main()
