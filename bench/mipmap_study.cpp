// The mip-mapping study (docs/textures.md, "Mip-mapping"): a strongly minified texture
// (scenes/minified-floor.json, made by scripts/make_minified_floor.py) rendered by the local models and
// the path tracer at 1, 4, 16 and 64 spp with bilinear and with trilinear lookups, each against a
// converged reference (the path tracer, bilinear, at --ref-spp): RMSE, and RMSE of 4 x 4-pixel block
// means (the structured part of the error, moire and blur, which pixel noise barely reaches); then the
// cost, the two filters' render seconds alternated --runs times at 16 spp (medians and the median of
// the paired ratios, same run), and the pyramid's memory and build time. Not a test.
//
//   cmake --build build --target mipmap_study && build/mipmap_study scenes/minified-floor.json
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <string>
#include <vector>
#include "rendeq/integrators/render.hpp"
#include "rendeq/scene/loader.hpp"
#include "rendeq/scene/mipmap.hpp"

using namespace rendeq;

namespace {

double rmse(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.px.size(); ++i)
    for (int c = 0; c < 3; ++c) s += std::pow(double(a.px[i][c]) - double(b.px[i][c]), 2);
  return std::sqrt(s / (3.0 * double(a.px.size())));
}

// The RMSE of the k x k block means (whole blocks only).
double block_rmse(const Image& a, const Image& b, int k) {
  double s = 0;
  int n = 0;
  for (int by = 0; by + k <= a.height; by += k)
    for (int bx = 0; bx + k <= a.width; bx += k) {
      Color d(0.f);
      for (int y = by; y < by + k; ++y)
        for (int x = bx; x < bx + k; ++x) d += a.at(x, y) - b.at(x, y);
      d /= float(k * k);
      s += double(glm::dot(d, d)), n += 3;
    }
  return std::sqrt(s / n);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

RenderResult run(const Scene& s, IntegratorKind k, TextureFilter f, int spp, std::uint64_t seed) {
  RenderSettings st;
  st.integrator = k, st.texture_filter = f, st.spp = spp, st.seed = seed, st.threads = 2;
  return render(s, st);
}

void memory(const Scene& s) {
  std::set<const TextureImage*> seen;
  for (const Material& m : s.materials)
    if (m.textures)
      for (const TextureBinding& b : m.textures->bindings)
        if (b.tex.image && seen.insert(b.tex.image.get()).second) {
          const TextureImage& im = *b.tex.image;
          std::vector<double> secs;
          for (int i = 0; i < 5; ++i) {
            TextureImage copy = im;
            const auto t0 = std::chrono::steady_clock::now();
            build_mip_levels(copy);
            secs.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
          }
          std::printf("texture %s: %dx%d, %zu texel bytes, pyramid %d levels %zu bytes (%.3f of the image), built in %.1f ms (median of 5)\n",
                      b.tex.source.c_str(), im.width, im.height, texel_bytes(im), im.levels(), mip_bytes(im),
                      double(mip_bytes(im)) / double(texel_bytes(im)), 1e3 * median(secs));
        }
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = "scenes/minified-floor.json";
  int ref_spp = 1024, runs = 5;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--ref-spp" && i + 1 < argc) ref_spp = std::atoi(argv[++i]);
    else if (a == "--runs" && i + 1 < argc) runs = std::atoi(argv[++i]);
    else path = a;
  }
  auto scene = load_scene(path);
  memory(*scene);
  const RenderResult ref = run(*scene, IntegratorKind::kPath, TextureFilter::kBilinear, ref_spp, 1000);
  double var = 0;
  for (const Color& v : ref.variance.px) var += double(v.x + v.y + v.z) / 3.0;
  std::printf("reference: path, bilinear, %d spp, %.1f s; its own noise (RMS of the pixel means' standard error) %.5f\n\n",
              ref_spp, ref.stats.seconds, std::sqrt(var / double(ref.variance.px.size())));
  std::printf("| integrator | filter | spp | RMSE | RMSE of 4x4 block means | seconds |\n| --- | --- | --- | --- | --- | --- |\n");
  for (IntegratorKind k : {IntegratorKind::kLocal, IntegratorKind::kPath})
    for (TextureFilter f : {TextureFilter::kBilinear, TextureFilter::kTrilinear})
      for (int spp : {1, 4, 16, 64}) {
        const RenderResult r = run(*scene, k, f, spp, 7);
        std::printf("| %s | %s | %d | %.5f | %.5f | %.3f |\n", enum_name(k), enum_name(f), spp, rmse(r.image, ref.image),
                    block_rmse(r.image, ref.image, 4), r.stats.seconds);
      }
  std::printf("\ncost at 16 spp, %d alternated runs each (render-loop seconds):\n", runs);
  for (IntegratorKind k : {IntegratorKind::kLocal, IntegratorKind::kPath}) {
    std::vector<double> bi, tri, ratio;
    for (int i = 0; i < runs; ++i) {
      bi.push_back(run(*scene, k, TextureFilter::kBilinear, 16, 7).stats.seconds);
      tri.push_back(run(*scene, k, TextureFilter::kTrilinear, 16, 7).stats.seconds);
      ratio.push_back(tri.back() / bi.back());
    }
    std::printf("  %s: bilinear median %.3f s, trilinear median %.3f s, paired ratio median %.3f (min %.3f, max %.3f)\n",
                enum_name(k), median(bi), median(tri), median(ratio), *std::min_element(ratio.begin(), ratio.end()),
                *std::max_element(ratio.begin(), ratio.end()));
  }
  return 0;
}
