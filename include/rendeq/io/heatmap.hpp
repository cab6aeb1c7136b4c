#pragma once
// The false-colour map of the per-pixel error (film/metrics.hpp, abs_error_image) that compare
// --heatmap and ladder write.
#include <string>
#include <vector>
#include "rendeq/film/image.hpp"

namespace rendeq {

// Viridis colour map, t in [0,1] -> sRGB in [0,1] [van der Walt & Smith 2015, "mpl colormaps";
// polynomial fit by M. Zucker 2020, shadertoy.com/view/WlfXRN].
Vec3 viridis(float t);
// The colour bar's tick values: 0, s, 2s, ... up to vmax, s the smallest of 1, 2 or 5 times a power
// of ten that needs at most max_intervals steps ({0} when vmax <= 0 or max_intervals < 1).
std::vector<double> colour_bar_ticks(double vmax, int max_intervals);
// A false-colour map of the per-pixel error (0 .. vmax; vmax <= 0: the 99th percentile of the
// error, or its maximum if that is 0; larger errors take the top colour) at the top left, and on its
// right a vertical colour bar with ticks at colour_bar_ticks (grey marks, white labels in a 5x7 pixel
// font, scaled with the map's height: 7 px up to 191 rows) and the quantity written upwards beside
// them ("MEAN |A-B| OVER RGB", shorter when the map is small; the canvas grows below a map too small
// for "|A-B|" or for two ticks). Non-finite errors are magenta. Returns the vmax used. Written with
// write_png_rgb8.
//
// The bar is drawn here, not by matplotlib: compare must write the same self-describing PNG on every
// machine, with or without python3-matplotlib. Plots made with matplotlib (plot_ladder.py) cut out the
// map and draw their own colour bar on the same scale.
double write_error_heatmap(const std::string& path, const Image& a, const Image& ref, double vmax = 0.0);

}  // namespace rendeq
