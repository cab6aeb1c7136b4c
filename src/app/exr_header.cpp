// The EXR header's rendeq: attributes (app/exr_header.hpp).
#include "rendeq/app/exr_header.hpp"

namespace rendeq {

std::map<std::string, std::string> exr_attributes(const ExrRecord& r) {
  std::map<std::string, std::string> a;
  auto text = [&](const char* key, const std::string& v) {
    if (!v.empty()) a[key] = v;
  };
  auto number = [&](const char* key, const auto& v) {
    if (v) a[key] = std::to_string(*v);  // doubles as %f (std::to_string)
  };
  number("rendeq:spp", r.spp);
  text("rendeq:stop_reason", r.stop_reason);
  number("rendeq:estimated_relative_rmse", r.estimated_relative_rmse);
  number("rendeq:seed", r.seed);
  text("rendeq:sampler", r.sampler);
  number("rendeq:render_seconds", r.render_seconds);
  text("rendeq:scene", r.scene);
  text("rendeq:integrator", r.integrator);
  number("rendeq:max_depth", r.max_depth);
  number("rendeq:resumed_spp", r.resumed_spp);
  number("rendeq:merged_parts", r.merged_parts);
  text("rendeq:adaptive", r.adaptive);
  text("rendeq:local", r.local);
  if (r.version) a["rendeq:version"] = RENDEQ_VERSION;
  text("rendeq:command_line", r.command_line);
  return a;
}

ExrRecord render_record(const RenderStats& s, const RenderSettings& st, const std::string& scene,
                        const std::string& command_line) {
  ExrRecord r;
  r.spp = std::uint64_t(s.spp);
  r.stop_reason = s.stop_reason;
  r.estimated_relative_rmse = s.estimated_rel_error;
  r.seed = st.seed;
  r.sampler = sampler_name(st.sampler);
  r.render_seconds = s.seconds;
  r.scene = scene;
  r.integrator = enum_name(st.integrator);
  r.max_depth = depth_limit(st);
  if (s.resumed_spp > 0) r.resumed_spp = std::uint64_t(s.resumed_spp);
  if (st.adaptive) r.adaptive = "pilot_spp=" + std::to_string(s.pilot_spp);
  r.local = local_description(st);
  r.version = true;
  r.command_line = command_line;
  return r;
}

const char* specular_name(const LocalSettings& ls) { return ls.normalized_specular ? "normalized" : "classic"; }

std::string local_description(const RenderSettings& st) {
  if (st.integrator != IntegratorKind::kLocal) return "";
  const LocalSettings& ls = st.local;
  return std::string("lighting=") + enum_name(ls.lighting) + " shading=" + enum_name(ls.shading) +
         " tessellation=" + std::to_string(ls.tessellation) + " ambient=" + enum_name(ls.ambient) +
         " specular=" + specular_name(ls);
}

}  // namespace rendeq
