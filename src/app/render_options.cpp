// The options of a render checked and made into its settings (app/render_options.hpp), for the CLI
// and the Python module alike.
#include "rendeq/app/render_options.hpp"
#include <cmath>
#include <cstdio>

namespace rendeq {

namespace {

// The checks of one set of options, with the messages in the front end's spelling.
struct Checker {
  OptionSpelling spelling;

  std::string name(const std::string& option) const { return option_name(option, spelling); }

  template <class E> E member(const char* option, const std::string& value) const {
    if (auto e = enum_from_name<E>(value)) return *e;
    std::string all;
    for (const auto& n : enum_names<E>()) all += (all.empty() ? "" : ", ") + n;
    throw OptionError(name(option) + ": unknown value '" + value + "' (one of " + all + ")");
  }

  void range(const char* option, std::int64_t v, const IntRange& r) const {
    if (v < r.lo || v > r.hi) throw OptionError(name(option) + " must be in " + r.text + ", got " + std::to_string(v));
  }

  // `what` says the range, e.g. "a finite number of seconds >= 0".
  void finite(const char* option, double v, double lo, double hi, const char* what) const {
    if (std::isfinite(v) && v >= lo && v <= hi) return;
    char got[32];
    std::snprintf(got, sizeof got, "%g", v);
    throw OptionError(name(option) + " must be " + what + ", got " + got);
  }
};

LocalSettings local_settings(const RenderOptions& o, const Checker& c) {
  LocalSettings ls;
  ls.lighting = c.member<LocalLighting>("lighting", o.lighting.value_or("material"));
  ls.shading = c.member<LocalShading>("shading", o.shading.value_or("phong"));
  ls.ambient = c.member<LocalAmbient>("ambient", o.ambient.value_or("scene"));
  const std::int64_t t = o.tessellation.value_or(0);
  if (t == 1 || t < kTessellationRange.lo || t > kTessellationRange.hi)
    throw OptionError(c.name("tessellation") + ": a sphere needs 2 to 1024 latitude bands (0: the default), got " +
                      std::to_string(t));
  ls.tessellation = int(t);
  ls.normalized_specular = !o.classic_specular.value_or(false);
  return ls;
}

// The local model's options are refused with another integrator.
void check_local_options(const RenderOptions& o, const Checker& c) {
  const std::pair<const char*, bool> given[] = {{"lighting", bool(o.lighting)},
                                                 {"shading", bool(o.shading)},
                                                 {"tessellation", bool(o.tessellation)},
                                                 {"ambient", bool(o.ambient)},
                                                 {"classic_specular", bool(o.classic_specular)}};
  for (const auto& [option, is_given] : given) {
    if (!is_given) continue;
    if (c.spelling == OptionSpelling::kCli)
      throw OptionError(c.name(option) + ": only applies to --integrator local");
    throw OptionError("lighting, shading, ambient, tessellation and classic_specular only apply to "
                      "integrator='local'");
  }
}

}  // namespace

std::string option_name(const std::string& name, OptionSpelling spelling) {
  if (spelling == OptionSpelling::kPython) return name;
  std::string s = "--" + name;
  for (char& ch : s)
    if (ch == '_') ch = '-';
  return s;
}

RenderSettings make_render_settings(const RenderOptions& o, OptionSpelling spelling) {
  const Checker c{spelling};
  RenderSettings st;
  st.integrator = c.member<IntegratorKind>("integrator", o.integrator);
  st.estimator = c.member<Estimator>("estimator", o.estimator);
  st.sampler = c.member<SamplerKind>("sampler", o.sampler);
  st.texture_filter = c.member<TextureFilter>("texture_filter", o.texture_filter);
  if (o.spp) c.range("spp", *o.spp, kSppRange);
  c.finite("time", o.time, 0, 1e12, "a finite number of seconds >= 0 (0: no time budget)");
  if (o.target_error != 0)
    c.finite("target_error", o.target_error, kTargetErrorMin, kTargetErrorMax, "a finite number in [1e-9, 10] (0: none)");
  c.range("max_depth", o.max_depth, kMaxDepthRange);
  c.range("threads", o.threads, kThreadsRange);
  if (o.kernel != "planned" && o.kernel != "general")
    throw OptionError(c.name("kernel") + ": unknown value '" + o.kernel + "' (one of planned, general)");
  st.spp = int(o.spp.value_or(16));
  if ((o.time > 0 || o.target_error > 0) && !o.spp) st.spp = 0;  // open-ended
  st.seed = o.seed;
  st.time_budget = o.time;
  st.target_error = o.target_error;
  st.threads = int(o.threads);
  st.progress = o.progress;
  st.adaptive = o.adaptive;
  st.debug_nan = o.debug_nan;
  st.general_kernel = o.kernel == "general";
  ParsedEffects effects;
  try {
    effects = parse_effects(o.effects);
  } catch (const std::invalid_argument& e) {
    throw OptionError(c.name("effects") + ": " + e.what());
  }
  st.effects = effects.limits;
  // The one depth setting: max_depth and the effects' max-depth=D, the tighter when both are given.
  st.max_depth = min_depth(int(o.max_depth), effects.max_depth.value_or(-1));
  if (st.integrator == IntegratorKind::kLocal) st.local = local_settings(o, c);
  else check_local_options(o, c);
  return st;
}

}  // namespace rendeq
