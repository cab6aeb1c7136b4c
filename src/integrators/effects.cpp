// The effect plan: rules that decide, from the scene alone, which parts of the estimator can
// contribute, so the render dispatches once to a kernel without the rest (docs/effects.md, "Effect plan").
#include "rendeq/integrators/effects.hpp"
#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace rendeq {

ParsedEffects parse_effects(const std::string& list) {
  ParsedEffects parsed;
  EffectLimits& e = parsed.limits;
  std::stringstream ss(list);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    if (tok.empty()) continue;
    if (tok == "no-shadows") e.shadows = false;
    else if (tok == "no-glossy-chains") e.continue_lobes &= ~unsigned(kGlossy);
    else if (tok == "no-specular-chains") e.continue_lobes &= ~unsigned(kSpecular);
    else if (tok == "no-diffuse-chains") e.continue_lobes &= ~unsigned(kDiffuse);
    else if (tok.rfind("max-depth=", 0) == 0) {
      try {
        std::size_t used = 0;
        const int d = std::stoi(tok.substr(10), &used);
        if (used != tok.size() - 10 || d < 0) throw std::invalid_argument("");
        parsed.max_depth = d;
      } catch (const std::exception&) {
        throw std::invalid_argument("--effects: '" + tok + "' needs a depth >= 0");
      }
    } else {
      throw std::invalid_argument("--effects: unknown effect '" + tok +
                                  "' (known: no-shadows, no-diffuse-chains, no-glossy-chains, "
                                  "no-specular-chains, max-depth=D)");
    }
  }
  return parsed;
}

namespace {

// Is p strictly inside the closed convex solid? (Outward faces: inside all their planes.)
bool inside_convex(const Scene& s, const Vec3& p) {
  if (!s.spheres.empty()) {
    const Sphere& sp = s.spheres[0];
    return glm::length(DVec3(p) - sp.center) < sp.radius;
  }
  const Mesh& m = s.meshes[0];
  for (std::size_t t = 0; t < m.ng.size(); ++t)
    if (glm::dot(p - m.p[m.idx[3 * t]], m.ng[t]) >= 0.f) return false;
  return true;
}

void add_rule(EffectPlan& p, std::string name, std::string decision, std::string reason) {
  decision.erase(decision.find_last_not_of(' ') + 1);  // "area " from the lists below: no trailing space
  p.rules.push_back({std::move(name), std::move(decision), std::move(reason)});
}

// What the scene has: its light types and the lobes of the materials that shapes use.
void plan_scene_contents(const Scene& scene, EffectPlan& p) {
  for (const Light& l : scene.lights) {
    if (l.is_delta()) p.delta_lights = true;
    else if (l.type == Light::Type::kEnvironment) p.environment = true;
    else p.area_lights = true;
  }
  for_each_used_material(scene, [&](const Material&, unsigned flags) { p.lobes |= flags; });
  p.reflects = p.lobes != 0;
  std::ostringstream lights;
  lights << (p.delta_lights ? "delta " : "") << (p.area_lights ? "area " : "")
         << (!p.environment ? "" : scene.environment_map ? "environment-map" : "environment");
  add_rule(p, "lights", lights.str().empty() ? "none" : lights.str(),
           scene.environment_map ? "light types in the scene; the environment is an image, sampled by luminance x sin theta"
                                 : "light types in the scene");
  std::ostringstream lobes;
  lobes << (p.lobes & kDiffuse ? "diffuse " : "") << (p.lobes & kGlossy ? "glossy " : "")
        << (p.lobes & kSpecular ? "specular " : "") << (p.lobes & kTransmission ? "transmission" : "");
  add_rule(p, "lobes", lobes.str().empty() ? "none" : lobes.str(), "lobes of the materials that shapes use");
}

// Depth: the render's limit (RenderSettings::max_depth, --effects max-depth=D included); 0 when
// nothing reflects.
void plan_depth(int max_depth, EffectPlan& p) {
  p.max_depth = max_depth;
  if (!p.reflects) {
    p.max_depth = 0;
    add_rule(p, "max depth", "0", "no surface reflects light: only emission seen directly contributes");
  }
}

// Next-event estimation: asked for, and something it can apply to.
void plan_nee(const Scene& scene, Estimator estimator, EffectPlan& p) {
  const char* rule = "next-event estimation";
  p.nee = estimator != Estimator::kBsdf;
  if (!p.nee) add_rule(p, rule, "off", "the BSDF-sampling estimator was asked for");
  else if (scene.lights.empty()) p.nee = false, add_rule(p, rule, "off", "the scene has no lights");
  else if (!(p.lobes & (kDiffuse | kGlossy)))
    p.nee = false, add_rule(p, rule, "off", "no diffuse or glossy lobe: light sampling never applies");
  else if (p.max_depth == 0) p.nee = false, add_rule(p, rule, "off", "max depth 0");
  else add_rule(p, rule, "on", "lights and non-delta lobes exist");
}

// MIS: only where BSDF sampling can find a light that NEE also samples.
void plan_mis(Estimator estimator, EffectPlan& p) {
  p.mis = p.nee && estimator == Estimator::kMis;
  if (p.mis && !p.area_lights && !p.environment) {
    p.mis = false;
    add_rule(p, "MIS", "off", "only point/directional lights: BSDF sampling can never hit a light, NEE alone is exact");
  } else if (p.mis) {
    add_rule(p, "MIS", "on", "area or environment lights can be reached by both NEE and BSDF sampling");
  } else if (p.nee) {
    add_rule(p, "MIS", "off", "the NEE-only estimator was asked for");
  }
}

// Shadows of one convex solid: off when the camera and every light are on the same side of its
// surface, and then depth 1 when seen from outside without area lights.
void plan_convex_shadows(const Scene& scene, EffectPlan& p) {
  // A convex solid cannot block a segment from a point on it unless the segment runs through the
  // solid, i.e. the viewer and the light are on different sides, where the light cannot reach the
  // viewer through the surface anyway. So: camera and lights all outside (or all inside).
  bool cam_in = inside_convex(scene, scene.camera.position);
  bool same_side = true;
  for (const Light& l : scene.lights) {
    if (l.type == Light::Type::kPoint) same_side &= inside_convex(scene, l.p) == cam_in;
    else if (l.type == Light::Type::kDirectional || l.type == Light::Type::kEnvironment) same_side &= !cam_in;
    // area lights: the solid itself emits; points on it see each other through its inside only
  }
  if (!same_side) {
    add_rule(p, "shadow rays", "on", "one convex solid, but the camera and some light are on different sides");
    return;
  }
  p.shadows = false;
  p.shadows_possible = false;
  add_rule(p, "shadow rays", "off", "one convex solid with the camera and every light on the same side: nothing can occlude");
  if (!cam_in && !p.area_lights) {
    p.max_depth = min_depth(p.max_depth, 1);
    add_rule(p, "max depth", "1", "light leaving a convex solid seen from outside never returns to it");
  }
}

// Shadow rays: off when --effects says so, without NEE, or where nothing can occlude.
void plan_shadows(const Scene& scene, const EffectLimits& limits, EffectPlan& p) {
  const bool single_convex = (scene.meshes.empty() && scene.spheres.size() == 1) ||
                             (scene.spheres.empty() && scene.meshes.size() == 1 && scene.meshes[0].convex &&
                              scene.instances.size() <= 1 && (scene.instances.empty() || scene.instances[0].identity));
  p.shadows = limits.shadows;
  if (!limits.shadows) {
    p.shadows_possible = true;
    add_rule(p, "shadow rays", "off", "restricted by --effects no-shadows (lights are never occluded)");
  } else if (!p.nee) {
    p.shadows = false;
    add_rule(p, "shadow rays", "off", "no next-event estimation");
  } else if (single_convex && std::any_of(scene.materials.begin(), scene.materials.end(),
                                          [](const Material& m) { return m.alpha != nullptr; })) {
    // Light through the mask's holes reaches the inside (docs/textures.md, "Alpha masks").
    add_rule(p, "shadow rays", "on", "one convex solid, but a material has an alpha mask (light reaches its inside)");
  } else if (single_convex && (p.lobes & kTransmission)) {
    // Light refracted into the solid reaches its inside, where its own surface can occlude.
    add_rule(p, "shadow rays", "on", "one convex solid, but its material transmits (light reaches its inside)");
  } else if (single_convex) {
    plan_convex_shadows(scene, p);
  } else {
    add_rule(p, "shadow rays", "on", "more than one shape, or a shape that is not known to be convex");
  }
}

struct LobeName {
  unsigned bit;
  const char *name, *cut_token;  // the --effects token that cuts its chains
};
constexpr LobeName kLobeNames[] = {{kDiffuse, "diffuse", "no-diffuse-chains"},
                                   {kGlossy, "glossy", "no-glossy-chains"},
                                   {kSpecular, "specular", "no-specular-chains"}};

// The names of the lobes in `lobes` joined by `conj` ("diffuse and glossy"), or "none".
std::string lobe_names(unsigned lobes, const char* conj) {
  std::vector<std::string> names;
  for (const LobeName& l : kLobeNames)
    if (lobes & l.bit) names.emplace_back(l.name);
  std::string s = names.empty() ? "none" : names[0];
  for (std::size_t i = 1; i < names.size(); ++i) s += (i + 1 == names.size() ? conj : ", ") + names[i];
  return s;
}

// Why only some lobes continue: the chains cut and the --effects tokens that cut them, and when the
// cut changes nothing in this scene (no such lobe, or paths end before they could continue).
std::string continuation_reason(const EffectPlan& p) {
  const unsigned cut = (kDiffuse | kGlossy | kSpecular) & ~p.continue_lobes;
  std::string tokens;
  for (const LobeName& l : kLobeNames)
    if (cut & l.bit) {
      if (!tokens.empty()) tokens += ',';
      tokens += l.cut_token;
    }
  std::string r = lobe_names(cut, " and ") + " chains cut by --effects " + tokens;
  if (const unsigned absent = cut & ~p.lobes)
    r += "; the scene has no " + lobe_names(absent, " or ") + " lobe, cutting " +
         ((absent & (absent - 1)) ? "them" : "it") + " changes nothing";
  if (p.max_depth == 0) r += "; max depth 0: no path reaches a bounce, the cut changes nothing";
  if (p.max_depth == 1) r += "; max depth 1: a path ends with what its first bounce finds, the cut changes nothing";
  return r;
}

// Which lobes a path continues through (--effects no-*-chains), and why.
void plan_continuation(const EffectLimits& limits, EffectPlan& p) {
  p.continue_lobes = limits.continue_lobes;
  if (p.continue_lobes != (kDiffuse | kGlossy | kSpecular))
    add_rule(p, "path continuation", lobe_names(p.continue_lobes, " and "), continuation_reason(p));
  if (!(p.lobes & kSpecular)) add_rule(p, "specular chains", "none", "no mirror in the scene");
}

}  // namespace

// The steps in order: each may use what the ones before decided (docs/effects.md, "Effect plan").
EffectPlan plan_effects(const Scene& scene, Estimator estimator, int max_depth, const EffectLimits& limits) {
  EffectPlan p;
  plan_scene_contents(scene, p);
  plan_depth(max_depth, p);
  plan_nee(scene, estimator, p);
  plan_mis(estimator, p);
  plan_shadows(scene, limits, p);
  plan_continuation(limits, p);
  add_rule(p, "kernel", p.kernel_name(), "dispatched once per render");
  return p;
}

std::string EffectPlan::kernel_name() const {
  std::string k = "path<";
  k += nee ? "nee" : "no-nee";
  k += mis ? ",mis" : ",no-mis";
  k += shadows ? ",shadows" : ",no-shadows";
  k += ">";
  if (max_depth >= 0) k += " max-depth " + std::to_string(max_depth);
  return k;
}

std::string EffectPlan::explain() const {
  std::ostringstream os;
  os << "effect plan:\n";
  for (const auto& r : rules) os << "  " << r.name << ": " << r.decision << "  (" << r.reason << ")\n";
  return os.str();
}

}  // namespace rendeq
