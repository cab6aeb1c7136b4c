#pragma once
// The rungs of the effect ladder (docs/effects.md, "The effect ladder"): `rendeq ladder` renders them, and
// tests/test_ladder_nesting.cpp checks that the nested rungs do nest.
#include <string>
#include <vector>
#include "rendeq/integrators/local_settings.hpp"

namespace rendeq {

struct LadderRung {
  std::string id, description;
  bool local = false;                           // a local model (render_local), not the path tracer
  LocalShading shading = LocalShading::kPhong;  // of a local rung
  std::string effects;                          // --effects of a path-traced rung
  // A restriction of the full light transport (a subset of its light paths, docs/effects.md, "Effect plan");
  // each nested rung simulates a superset of the light paths of the nested rung before it.
  bool nested = false;
};

inline const std::vector<LadderRung>& ladder_rungs() {
  static const std::vector<LadderRung> r = {
      {"local-flat", "local model, flat shading", true, LocalShading::kFlat, "", false},
      {"local-gouraud", "local model, Gouraud shading", true, LocalShading::kGouraud, "", false},
      {"local-phong", "local model, Phong shading", true, LocalShading::kPhong, "", false},
      {"direct-unshadowed", "direct lighting, no shadows (path tracer, max depth 1)", false, LocalShading::kPhong,
       "max-depth=1,no-shadows", false},
      {"direct", "+ shadows (max depth 1)", false, LocalShading::kPhong, "max-depth=1", true},
      {"one-bounce", "+ one diffuse indirect bounce (max depth 2, diffuse continuation only)", false,
       LocalShading::kPhong, "max-depth=2,no-glossy-chains,no-specular-chains", true},
      {"full", "full path tracing (+ mirror and glossy chains, unlimited depth)", false, LocalShading::kPhong, "",
       true},
  };
  return r;
}

}  // namespace rendeq
