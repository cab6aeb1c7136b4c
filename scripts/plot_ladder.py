#!/usr/bin/python3
"""The effect-ladder strip: each rung's image (top) with its error map (bottom), titled with its time and
relative RMSE, and one colour bar for the error maps, with ticks and the quantity it shows.

usage: plot_ladder.py DIR VMAX     (DIR from `rendeq ladder`, holding ladder.csv and N-ID.png, N-ID-error.png)

The panels are placed in inches, not by a grid: each panel has the image's own aspect, so there is no
gap between the two rows or beside the panels other than a thin fixed margin, and the colour bar has the
height of the error row (it takes no width from the panels). The titles are 9 pt, as legible as the
colour bar's labels. The error maps are the heat map PNGs (`compare --heatmap`) cut to the map: the
colour bar those carry on their right is replaced by matplotlib's, on the same scale 0 .. VMAX.
"""
import csv, os, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib import cm, colors

PANEL_W = 1.8      # inches per panel
GAP = 0.06         # between panels and between the two rows
TITLE_H = 0.42     # two 9 pt lines above the image row
LEFT = 0.3         # the row labels
BAR_GAP, BAR_W, BAR_LABELS = 0.1, 0.14, 0.85  # the colour bar and its tick labels and title
FONT = 9


def main(d, vmax):
    rows = list(csv.DictReader(open(os.path.join(d, "ladder.csv"))))
    if not rows:
        sys.exit(f"plot_ladder.py: {os.path.join(d, 'ladder.csv')} has no rungs")
    n = len(rows)
    first = plt.imread(os.path.join(d, f"1-{rows[0]['rung']}.png"))
    h, w = first.shape[0], first.shape[1]
    ph = PANEL_W * h / w
    fig_w = LEFT + n * PANEL_W + (n - 1) * GAP + BAR_GAP + BAR_W + BAR_LABELS
    fig_h = TITLE_H + 2 * ph + GAP + 0.05
    fig = plt.figure(figsize=(fig_w, fig_h), dpi=100)

    def axes_at(x, y, width, height):  # inches from the bottom left
        return fig.add_axes([x / fig_w, y / fig_h, width / fig_w, height / fig_h])

    for i, r in enumerate(rows):
        stem = f"{i + 1}-{r['rung']}"
        img = plt.imread(os.path.join(d, stem + ".png"))
        err = plt.imread(os.path.join(d, stem + "-error.png"))
        x = LEFT + i * (PANEL_W + GAP)
        top = axes_at(x, 0.05 + ph + GAP, PANEL_W, ph)
        bottom = axes_at(x, 0.05, PANEL_W, ph)
        top.imshow(img, aspect="auto")
        top.set_title(f"{i + 1}. {r['rung']}\n{float(r['seconds']):.2f} s, rel. RMSE {float(r['rel_rmse']):.3g}",
                      fontsize=FONT, pad=3)
        # The heat map PNG has the map at its top left and its own colour bar on the right: the map only.
        bottom.imshow(err[:img.shape[0], :img.shape[1]], aspect="auto")
        for ax in (top, bottom):
            ax.set_xticks([])
            ax.set_yticks([])
        if i == 0:
            top.set_ylabel("image", fontsize=FONT)
            bottom.set_ylabel("error map", fontsize=FONT)
    cax = axes_at(LEFT + n * PANEL_W + (n - 1) * GAP + BAR_GAP, 0.05, BAR_W, ph)
    bar = fig.colorbar(cm.ScalarMappable(norm=colors.Normalize(0, vmax), cmap="viridis"), cax=cax)
    bar.ax.tick_params(labelsize=FONT - 1)
    bar.set_label("|error|\nmean over RGB", fontsize=FONT)  # two lines: fits a 1-inch bar
    fig.savefig(os.path.join(d, "ladder-strip.png"), bbox_inches="tight", pad_inches=0.04, pil_kwargs={"optimize": True})


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__.split("\n\n")[1])
    main(sys.argv[1], float(sys.argv[2]))
