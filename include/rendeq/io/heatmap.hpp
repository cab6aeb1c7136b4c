#pragma once
// The false-colour map of the per-pixel error (film/metrics.hpp, abs_error_image) that compare
// --heatmap and ladder write.
#include <string>
#include "rendeq/film/image.hpp"

namespace rendeq {

// Viridis colour map, t in [0,1] -> sRGB in [0,1] [van der Walt & Smith 2015, "mpl colormaps";
// polynomial fit by M. Zucker 2020, shadertoy.com/view/WlfXRN].
Vec3 viridis(float t);
// A false-colour map of the per-pixel error (0 .. vmax; vmax <= 0: the 99th percentile of the
// error, or its maximum if that is 0) with a vertical colour bar labelled with 0 and vmax on the
// right. Non-finite errors are magenta. Returns the vmax used. Written with write_png_rgb8.
double write_error_heatmap(const std::string& path, const Image& a, const Image& ref, double vmax = 0.0);

}  // namespace rendeq
