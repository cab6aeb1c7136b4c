#pragma once
// bdpt's variants that the tests render (render(scene, settings, kernel), integrators/render.hpp):
// instances of bdpt's kernel template with a policy of their own (src/integrators/bdpt_kernel.hpp,
// BdptPolicy), here in the tests and not in the product: the deliberately broken variants the
// statistical tests must catch, each strategy alone, the splits without their mask.
#include <cmath>
#include "../src/integrators/bdpt_kernel.hpp"
#include "rendeq/integrators/render.hpp"

namespace rendeq::test {

// Broken: the connection's geometry term without the light-side cosine.
struct NoConnectionCosine : bdpt::BdptPolicy {
  static float light_cosine(const Vec3& /*w*/, const bdpt::Vertex& /*qs*/) { return 1.f; }
};
// Broken: the connection to the camera without the area-to-solid-angle Jacobian cos/d^2.
struct NoCameraJacobian : bdpt::BdptPolicy {
  static void camera_importance(bdpt::CameraHit& ch, const Camera& cam) {
    ch.importance *= ch.dist * ch.dist / std::fabs(glm::dot(ch.wi, cam.forward));
  }
};
// Broken: a split's emission averaged without the sample's own estimate (sum / n, not / (1 + n)).
struct SplitMean : bdpt::BdptPolicy {
  static constexpr int split_estimates(int n) { return n; }
};
// The splits in every pixel (the mask must not change the image).
struct NoSplitMask : bdpt::BdptPolicy {
  static constexpr bool kSplitMask = false;
};
// The strategy (s, t) alone, weight 1, of policy B (docs/bdpt.md, "Tests").
template <int S, int T, class B = bdpt::BdptPolicy>
struct Alone : B {
  static constexpr int kS = S, kT = T;
  static constexpr bool all() { return false; }
};

// The kernel of policy P, for render(scene, settings, kernel).
template <class P>
PathKernel bdpt_variant() {
  return &bdpt::kernel<P>;
}

}  // namespace rendeq::test
