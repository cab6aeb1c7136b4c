#!/usr/bin/python3
"""Log-log plot of relative RMSE against render time from a `rendeq converge` CSV.

usage: plot_convergence.py convergence.csv out.png [title]

Each (estimator, sampler) series is a line: one colour per estimator, solid for the sobol sampler,
dashed for independent samples, dash-dotted for sobol+adaptive, dash-dot-dotted for
independent+adaptive (the legend lists the styles of the samplers present only). The local models
(estimator names local-*) are single points with their own markers. A thin dotted t^(-1/2) guide per
estimator, through its first point (of the independent series when there is one), spans only that
estimator's own time range and shows the ideal Monte Carlo slope. Every series and local point has a
legend entry; the legend sits outside the axes, so no label covers the data. The axes label the
decades and their 2s and 5s as plain numbers. Reads CSVs without the series/sampler columns (older runs) too.
"""
import csv, math, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter

ESTIMATOR_COLOURS = {"bsdf": "tab:blue", "nee": "tab:orange", "mis": "tab:green"}
EXTRA_COLOURS = ["tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan"]
LOCAL_STYLE = {"local-flat": ("s", "tab:red"), "local-gouraud": ("D", "tab:gray"), "local-phong": ("^", "black")}
# Line style per sampler, and its name in the legend; dotted is the ideal guide's.
SAMPLER_LINES = {"sobol": ("-", "solid"), "independent": ("--", "dashed"), "sobol+adaptive": ("-.", "dash-dotted"),
                 "independent+adaptive": ((0, (4, 1.5, 1, 1.5, 1, 1.5)), "dash-dot-dotted")}
OTHER_LINE = ((0, (8, 2)), "long-dashed")


def plain(v, _pos):  # 0.2 rather than 2x10^-1: the errors and times read as numbers
    return f"{v:g}"


def two_and_five(v, _pos):  # label the minor ticks at 2 and 5 of each decade, so every decade reads
    m = round(v / 10 ** math.floor(math.log10(v) + 1e-9), 6)
    return f"{v:g}" if m in (2, 5) else ""


rows = list(csv.DictReader(open(sys.argv[1])))
title = sys.argv[3] if len(sys.argv) > 3 else ""
series = {}  # name -> (estimator, sampler, points)
for r in rows:
    est = r["estimator"]
    name = r.get("series") or est
    sampler = r.get("sampler") or ""
    t, e = float(r["seconds"]), float(r["rel_rmse"])
    if t > 0 and e > 0:
        series.setdefault(name, (est, sampler, []))[2].append((t, e, int(r["spp"])))

colours = dict(ESTIMATOR_COLOURS)
for est, _, _ in series.values():
    if not est.startswith("local") and est not in colours:
        colours[est] = EXTRA_COLOURS[len(colours) % len(EXTRA_COLOURS)]

fig, ax = plt.subplots(figsize=(8.6, 5), dpi=110)
guides = {}  # estimator -> (anchor point, t_min, t_max)
local_k = 0
for name, (est, sampler, pts) in series.items():
    pts.sort(key=lambda p: p[2])  # in sample-count order: timing noise must not reorder the curve
    if est.startswith("local"):  # a local model: one fast, biased point
        marker, colour = LOCAL_STYLE.get(est, ("P", EXTRA_COLOURS[local_k % len(EXTRA_COLOURS)]))
        local_k += 1
        for t, e, spp in pts:
            ax.scatter([t], [e], marker=marker, color=colour, s=30, zorder=3,
                       label=f"{name} ({spp} spp, biased)")
        continue
    ls = SAMPLER_LINES.get(sampler, OTHER_LINE)[0]
    # The line style names the sampler (legend entries below); a series is labelled by its name, which
    # carries the sampler when several are compared (nee/independent).
    ax.plot([p[0] for p in pts], [p[1] for p in pts], ls=ls, marker="o", ms=3, lw=1.3, color=colours[est], label=name)
    t0, t1 = min(p[0] for p in pts), max(p[0] for p in pts)
    g = guides.get(est)
    anchor = pts[0] if g is None or sampler == "independent" else g[0]
    guides[est] = (anchor, min(t0, g[1]) if g else t0, max(t1, g[2]) if g else t1)

for est, ((ta, ea, _), tmin, tmax) in guides.items():
    ts = [tmin, tmax]
    ax.plot(ts, [ea * (t / ta) ** -0.5 for t in ts], ":", color=colours[est], lw=0.9, alpha=0.8)
handles, labels = ax.get_legend_handles_labels()
if guides:
    handles.append(Line2D([], [], ls=":", color="0.3", lw=0.9))
    labels.append("ideal $t^{-1/2}$ (per estimator)")
samplers = []  # the samplers present, in series order: one style entry each, none for absent ones
for est, sampler, _ in series.values():
    if sampler and not est.startswith("local") and sampler not in samplers:
        samplers.append(sampler)
for sampler in samplers:
    ls, style = SAMPLER_LINES.get(sampler, OTHER_LINE)
    handles.append(Line2D([], [], ls=ls, color="0.3"))
    labels.append(f"{style}: {sampler}")

ax.set_xscale("log")
ax.set_yscale("log")
for axis in (ax.xaxis, ax.yaxis):
    axis.set_major_formatter(FuncFormatter(plain))
    axis.set_minor_formatter(FuncFormatter(two_and_five))
    axis.set_tick_params(which="minor", labelsize=7)
ax.set_xlabel("render time (s)")
ax.set_ylabel("relative RMSE (RMSE / mean of reference)")
ax.set_title(f"error against time: {title}")
ax.grid(True, which="both", lw=0.3)
ax.legend(handles, labels, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0,
          frameon=False)
fig.tight_layout()
fig.savefig(sys.argv[2], pil_kwargs={"optimize": True})
