// Tests of the image metrics (film/metrics.hpp) and `rendeq compare`.
#include <catch2/catch.hpp>
#include <png.h>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <vector>
#include "rendeq/film/metrics.hpp"
#include "rendeq/io/heatmap.hpp"
#include "rendeq/io/output.hpp"
#include "support.hpp"

using namespace rendeq;
namespace fs = std::filesystem;

namespace {
Image constant(int w, int h, Color c) {
  Image im(w, h);
  for (auto& p : im.px) p = c;
  return im;
}

struct Rgb8 {
  int w = 0, h = 0;
  std::vector<unsigned char> px;
  Vec3 at(int x, int y) const {
    const std::size_t i = 3 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
    return Vec3(px[i], px[i + 1], px[i + 2]) / 255.f;
  }
};

Rgb8 read_png_rgb(const fs::path& path) {
  png_image img{};
  img.version = PNG_IMAGE_VERSION;
  REQUIRE(png_image_begin_read_from_file(&img, path.string().c_str()));
  img.format = PNG_FORMAT_RGB;
  Rgb8 out;
  out.w = int(img.width);
  out.h = int(img.height);
  out.px.resize(PNG_IMAGE_SIZE(img));
  REQUIRE(png_image_finish_read(&img, nullptr, out.px.data(), 0, nullptr));
  return out;
}
}  // namespace

TEST_CASE("metrics of identical images", "[compare]") {
  Image a = constant(8, 4, Color(0.3f, 0.5f, 2.f));
  ImageMetrics m = compare_images(a, a);
  CHECK(m.overall.rmse == 0.0);
  CHECK(m.overall.relmse == 0.0);
  CHECK(m.overall.mae == 0.0);
  CHECK(std::isinf(m.overall.psnr));
  CHECK(m.overall.count == 8 * 4 * 3);
  CHECK(metrics_json(m)["overall"]["psnr"].is_null());
}

TEST_CASE("metrics follow the documented definitions", "[compare]") {
  Image ref = constant(4, 4, Color(0.5f));
  Image a = constant(4, 4, Color(0.5f));
  for (auto& p : a.px) p.x = 0.6f;  // only red differs, by 0.1
  ImageMetrics m = compare_images(a, ref);
  const double d = double(0.6f) - double(0.5f);
  CHECK(m.channel[0].rmse == Approx(d));
  CHECK(m.channel[0].rel_rmse == Approx(d / 0.5));
  CHECK(m.channel[0].mae == Approx(d));
  CHECK(m.channel[0].relmse == Approx(d * d / (0.25 + 0.01)));
  CHECK(m.channel[0].psnr == Approx(10.0 * std::log10(1.0 / (d * d))));
  CHECK(m.channel[1].rmse == 0.0);
  CHECK(m.channel[2].mae == 0.0);
  CHECK(m.overall.rmse == Approx(std::sqrt(d * d / 3.0)));
  CHECK(m.overall.rel_rmse == Approx(std::sqrt(d * d / 3.0) / 0.5));
  CHECK(m.overall.mae == Approx(d / 3.0));
  CHECK(m.overall.relmse == Approx(d * d / 0.26 / 3.0));
  CHECK(m.overall.max_abs == Approx(d));
  // The reference is the second argument: relMSE is not symmetric.
  CHECK(compare_images(ref, a).channel[0].relmse == Approx(d * d / (double(0.6f) * double(0.6f) + 0.01)));
}

TEST_CASE("PSNR clamps both images to [0, 1]", "[compare]") {
  Image a = constant(2, 2, Color(3.f)), b = constant(2, 2, Color(1.f));
  ImageMetrics m = compare_images(a, b);
  CHECK(m.overall.rmse == Approx(2.0));
  CHECK(std::isinf(m.overall.psnr));
}

TEST_CASE("non-finite values are skipped and counted", "[compare]") {
  Image a = constant(2, 2, Color(0.5f)), b = constant(2, 2, Color(0.5f));
  a.px[0].y = std::numeric_limits<float>::quiet_NaN();
  b.px[3].z = std::numeric_limits<float>::infinity();
  ImageMetrics m = compare_images(a, b);
  CHECK(m.nonfinite == 2);
  CHECK(m.overall.count == 10);
  CHECK(m.overall.rmse == 0.0);
}

TEST_CASE("images of different sizes are refused", "[compare]") {
  Image a(4, 3), b(3, 4);
  CHECK_THROWS_AS(compare_images(a, b), SizeMismatch);
  CHECK_THROWS_WITH(compare_images(a, b), Catch::Contains("4x3") && Catch::Contains("3x4"));
}

TEST_CASE("the viridis colour map", "[compare]") {
  // matplotlib's viridis at 0 and 1: #440154 and #fde725.
  Vec3 lo = viridis(0.f), hi = viridis(1.f);
  CHECK(glm::length(lo - Vec3(0x44, 0x01, 0x54) / 255.f) < 0.03f);
  CHECK(glm::length(hi - Vec3(0xfd, 0xe7, 0x25) / 255.f) < 0.03f);
  for (int i = 0; i < 10; ++i) CHECK(luminance(viridis(i / 10.f)) < luminance(viridis((i + 1) / 10.f)));
}

TEST_CASE("the error heatmap has the map, a colour bar and labels", "[compare]") {
  Image ref = constant(40, 30, Color(0.5f)), a = ref;
  a.at(5, 5) = Color(1.5f);  // the largest error
  for (int x = 0; x < 40; ++x) a.at(x, 20) = Color(0.7f);
  fs::path out = rendeq::test::test_temp_path("rendeq_test_heatmap.png");
  double vmax = write_error_heatmap(out.string(), a, ref, 0.4);
  CHECK(vmax == 0.4);
  Rgb8 img = read_png_rgb(out);
  const int W = img.w, H = img.h;
  CHECK(W > 40 + 10);
  CHECK(H >= 30);  // a canvas taller than a small map, so that the bar's label fits
  CHECK(glm::length(img.at(0, 0) - viridis(0.f)) < 0.01f);           // no error
  CHECK(glm::length(img.at(5, 5) - viridis(1.f)) < 0.01f);           // clipped at vmax
  CHECK(glm::length(img.at(3, 20) - viridis(0.2f / 0.4f)) < 0.01f);  // error 0.2 of 0.4
  CHECK(glm::length(img.at(40 + 3 + 2, 0) - viridis(1.f)) < 0.01f);  // top of the bar
  CHECK(glm::length(img.at(40 + 3 + 2, H - 1) - viridis(0.f)) < 0.01f);
  int white = 0;  // label pixels
  for (int y = 0; y < H; ++y)
    for (int x = 40 + 3 + 8 + 3; x < W; ++x) white += img.at(x, y) == Vec3(1.f);
  CHECK(white > 10);
  // Default scale: the 99th percentile of the per-pixel error.
  CHECK(write_error_heatmap(out.string(), a, ref) == Approx((0.7f - 0.5f)).epsilon(1e-5));
}

TEST_CASE("the colour bar's ticks: 1, 2 or 5 times a power of ten, from 0 to at most vmax", "[compare]") {
  auto near = [](const std::vector<double>& got, const std::vector<double>& want) {
    if (got.size() != want.size()) return false;
    for (std::size_t i = 0; i < got.size(); ++i)
      if (std::fabs(got[i] - want[i]) > 1e-12 * std::max(1.0, want[i])) return false;
    return true;
  };
  CHECK(near(colour_bar_ticks(0.182, 6), {0, 0.05, 0.1, 0.15}));
  CHECK(near(colour_bar_ticks(0.4, 2), {0, 0.2, 0.4}));  // vmax itself when it is a tick
  CHECK(near(colour_bar_ticks(1.0, 6), {0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  CHECK(near(colour_bar_ticks(0.0777, 6), {0, 0.02, 0.04, 0.06}));
  CHECK(near(colour_bar_ticks(12345, 6), {0, 5000, 10000}));
  CHECK(near(colour_bar_ticks(3e-5, 6), {0, 5e-6, 1e-5, 1.5e-5, 2e-5, 2.5e-5, 3e-5}));
  CHECK(near(colour_bar_ticks(0.4, 0), {0}));  // no room: 0 only (the map then labels 0 and vmax)
  CHECK(near(colour_bar_ticks(0.0, 6), {0}));
}

TEST_CASE("the heatmap's colour bar has a tick with a label at each tick value and names its quantity",
          "[compare]") {
  const int N = 128;
  Image ref = constant(N, N, Color(0.5f)), a = ref;
  for (int y = 0; y < N; ++y)
    for (int x = 0; x < N; ++x) a.at(x, y) = Color(0.5f + 0.16f * float(x) / float(N - 1));
  fs::path out = rendeq::test::test_temp_path("rendeq_test_heatmap_ticks.png");
  REQUIRE(write_error_heatmap(out.string(), a, ref, 0.16) == 0.16);
  Rgb8 img = read_png_rgb(out);
  REQUIRE(img.h == N);  // the label fits beside a 128-pixel map
  // The bar at x = N + 3 .. N + 10; its ticks, grey, right of it; below 0.16: 0, 0.05, 0.10, 0.15.
  const int tick_x = N + 3 + 8;
  std::vector<int> rows;
  for (int y = 0; y < N; ++y)
    if (glm::length(img.at(tick_x, y) - Vec3(0.7f)) < 0.01f) rows.push_back(y);
  std::vector<int> want;
  for (double t : {0.15, 0.10, 0.05, 0.0}) want.push_back(int(std::lround((N - 1) * (1.0 - t / 0.16))));
  CHECK(rows == want);
  // Each tick's label: white text just right of its tick, at its height.
  for (int y : want) {
    int white = 0;
    for (int dy = -3; dy <= 3; ++dy)
      for (int x = tick_x + 2; x < tick_x + 2 + 4 * 6; ++x) white += img.at(x, std::clamp(y + dy, 0, N - 1)) == Vec3(1.f);
    CHECK(white > 10);
  }
  // The quantity, written upwards to the right of the labels: a column of text over most of the height.
  int first = N, last = -1;
  for (int y = 0; y < N; ++y)
    for (int x = img.w - 10; x < img.w; ++x)
      if (img.at(x, y) == Vec3(1.f)) first = std::min(first, y), last = std::max(last, y);
  CHECK(last - first > N / 2);
}

TEST_CASE("rendeq compare on the command line", "[compare]") {
  const std::string bin = RENDEQ_BINARY;
  fs::path dir = rendeq::test::test_temp_path("rendeq_test_compare");
  fs::create_directories(dir);
  Image ref = constant(16, 8, Color(0.5f)), a = constant(16, 8, Color(0.6f)), small = constant(8, 8, Color(0.5f));
  write_exr((dir / "ref.exr").string(), {{"", &ref}});
  write_exr((dir / "a.exr").string(), {{"", &a}});
  write_exr((dir / "small.exr").string(), {{"", &small}});
  auto run = [&](const std::string& args) {
    return WEXITSTATUS(std::system((bin + " compare " + args + " > " + (dir / "out.txt").string() + " 2>&1").c_str()));
  };
  fs::remove(dir / "m.json");
  CHECK(run((dir / "a.exr").string() + " " + (dir / "ref.exr").string() + " --heatmap " + (dir / "h.png").string() +
            " --json " + (dir / "m.json").string()) == 0);
  REQUIRE(fs::exists(dir / "m.json"));
  CHECK(fs::exists(dir / "h.png"));
  nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "m.json"));
  CHECK(j["overall"]["rmse"].get<double>() == Approx(0.1).epsilon(1e-5));
  CHECK(j["channels"]["G"]["rel_rmse"].get<double>() == Approx(0.2).epsilon(1e-5));
  CHECK(j["overall"]["psnr"].get<double>() == Approx(20.0).epsilon(1e-4));
  CHECK(run((dir / "a.exr").string() + " " + (dir / "small.exr").string()) == 2);
  std::ifstream msg(dir / "out.txt");
  std::string text((std::istreambuf_iterator<char>(msg)), std::istreambuf_iterator<char>());
  CHECK(text.find("different sizes") != std::string::npos);
  CHECK(text.find("16x8") != std::string::npos);
  CHECK(run((dir / "missing.exr").string() + " " + (dir / "ref.exr").string()) == 2);
}
