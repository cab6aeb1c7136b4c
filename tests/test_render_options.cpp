// The front ends' one options-to-settings function and one EXR header (app/render_options.hpp,
// app/exr_header.hpp): the ranges, messages naming the option in each front end's spelling, and the
// header keys `rendeq render` writes.
#include <catch2/catch.hpp>
#include "rendeq/app/exr_header.hpp"
#include "rendeq/app/render_options.hpp"

using namespace rendeq;

namespace {

// The message of the OptionError make_render_settings throws, or "" if it accepts the options.
std::string refusal(const RenderOptions& o, OptionSpelling s) {
  try {
    make_render_settings(o, s);
  } catch (const OptionError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("make_render_settings checks the ranges once, naming the option as each front end spells it",
          "[options]") {
  RenderOptions o;
  o.spp = 1 << 24;
  o.threads = 4096;
  CHECK(refusal(o, OptionSpelling::kCli).empty());
  o.spp = (1 << 24) + 1;
  CHECK(refusal(o, OptionSpelling::kPython) == "spp must be in [1, 2^24], got 16777217");
  CHECK(refusal(o, OptionSpelling::kCli) == "--spp must be in [1, 2^24], got 16777217");
  o.spp.reset();
  o.threads = 4097;
  CHECK(refusal(o, OptionSpelling::kPython) == "threads must be in [0, 4096], got 4097");
  o.threads = 0;
  o.target_error = 1e-12;
  CHECK(refusal(o, OptionSpelling::kCli).rfind("--target-error must be a finite number in [1e-9, 10]", 0) == 0);
  o.target_error = 0;
  o.integrator = "local";
  o.tessellation = 1025;
  CHECK(refusal(o, OptionSpelling::kPython).rfind("tessellation: a sphere needs 2 to 1024 latitude bands", 0) == 0);
  o.tessellation = 1;
  CHECK(!refusal(o, OptionSpelling::kCli).empty());
  o.tessellation = 1024;
  CHECK(make_render_settings(o, OptionSpelling::kCli).local.tessellation == 1024);
  o.integrator = "path";
  CHECK(refusal(o, OptionSpelling::kCli) == "--tessellation: only applies to --integrator local");
  o.tessellation.reset();
  o.effects = "no-such-effect";
  CHECK(refusal(o, OptionSpelling::kPython).rfind("effects: ", 0) == 0);
}

TEST_CASE("make_render_settings: spp 16 by default, open-ended with a time budget, the tighter depth",
          "[options]") {
  RenderOptions o;
  CHECK(make_render_settings(o, OptionSpelling::kCli).spp == 16);
  o.time = 2;
  CHECK(make_render_settings(o, OptionSpelling::kCli).spp == 0);
  o.spp = 64;
  CHECK(make_render_settings(o, OptionSpelling::kCli).spp == 64);
  o.max_depth = 5;
  o.effects = "max-depth=3";
  CHECK(make_render_settings(o, OptionSpelling::kCli).max_depth == 3);
}

TEST_CASE("exr_attributes writes what the record holds, render_record what rendeq render writes", "[options]") {
  RenderStats s;
  s.spp = 8, s.stop_reason = "spp", s.seconds = 1.5, s.estimated_rel_error = 0.25;
  RenderSettings st;
  st.seed = 7;
  const auto a = exr_attributes(render_record(s, st, "box.json", "rendeq render box.json"));
  const std::map<std::string, std::string> want{
      {"rendeq:spp", "8"}, {"rendeq:stop_reason", "spp"}, {"rendeq:estimated_relative_rmse", "0.250000"},
      {"rendeq:seed", "7"}, {"rendeq:sampler", "sobol"}, {"rendeq:render_seconds", "1.500000"},
      {"rendeq:scene", "box.json"}, {"rendeq:integrator", "path"}, {"rendeq:max_depth", "-1"},
      {"rendeq:version", RENDEQ_VERSION}, {"rendeq:command_line", "rendeq render box.json"}};
  CHECK(a == want);
  ExrRecord r;
  r.spp = 4, r.seed = 1, r.integrator = "bdpt";
  CHECK(exr_attributes(r) == std::map<std::string, std::string>{
                                 {"rendeq:spp", "4"}, {"rendeq:seed", "1"}, {"rendeq:integrator", "bdpt"}});
}
