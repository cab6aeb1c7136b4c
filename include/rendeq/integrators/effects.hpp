#pragma once
// The effect plan: which light transport a scene can have, worked out before rendering, and the
// kernel specialised for it (docs/effects.md, "Effect plan").
#include <optional>
#include <string>
#include <vector>
#include "rendeq/integrators/kinds.hpp"
#include "rendeq/scene/scene.hpp"

namespace rendeq {

// What the user allows (--effects); the plan never enables more than the scene needs. The depth
// limit is not here: it is RenderSettings::max_depth, the one setting (see ParsedEffects).
struct EffectLimits {
  bool shadows = true;        // "no-shadows": lights are never occluded (a local-model rung)
  unsigned continue_lobes = kDiffuse | kGlossy | kSpecular;  // "no-glossy-chains", "no-specular-chains"
};
// A parsed --effects list: the restrictions, and the depth of "max-depth=D" if given, which the
// caller combines with --max-depth (the tighter of the two, min_depth) into RenderSettings::max_depth.
struct ParsedEffects {
  EffectLimits limits;
  std::optional<int> max_depth;  // "max-depth=D", D >= 0
};
// Parses a comma-separated --effects list; throws std::invalid_argument naming a bad token.
ParsedEffects parse_effects(const std::string& list);

// The tighter of two depth limits, -1 meaning unlimited.
inline int min_depth(int a, int b) { return a < 0 ? b : b < 0 ? a : (a < b ? a : b); }

struct EffectRule {
  std::string name, decision, reason;
};

struct EffectPlan {
  // What the scene has.
  bool delta_lights = false, area_lights = false, environment = false;
  unsigned lobes = 0;             // union of BsdfFlags over the materials shapes use
  bool reflects = false;          // some surface reflects light (non-zero albedo)
  bool shadows_possible = true;   // some shadow ray could be blocked
  // What the kernel does.
  bool nee = true, mis = true, shadows = true;
  int max_depth = -1;
  unsigned continue_lobes = kDiffuse | kGlossy | kSpecular;
  std::vector<EffectRule> rules;
  std::string kernel_name() const;
  std::string explain() const;
};

EffectPlan plan_effects(const Scene& scene, Estimator estimator, int max_depth, const EffectLimits& limits);

}  // namespace rendeq
