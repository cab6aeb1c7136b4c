#pragma once
// The GGX (Trowbridge-Reitz) microfacet distribution [Trowbridge & Reitz 1975; Walter et al. 2007,
// "Microfacet Models for Refraction through Rough Surfaces", EGSR], the piece of microfacet theory
// that BRDFs share (the conductor bsdf/ggx.hpp, the rough dielectric bsdf/dielectric.hpp): the
// anisotropic distribution D, Smith's Lambda and the sampler of visible normals, in the shading frame
// (x the tangent dp/du, y the bitangent n x t, z the normal), with roughness ax along x and ay along y;
// ax = ay is isotropic. Everything is in double from the float directions: at roughness 1e-3, D
// reaches 3e5 and the terms (1 - hz^2)/a^2 and Lambda at grazing angles would lose their digits in float.
#include <algorithm>
#include <cmath>
#include "rendeq/math/vec.hpp"

namespace rendeq {

struct TrowbridgeReitz {
  double ax = 0.3, ay = 0.3;

  // Smith's Lambda for GGX, Lambda(w) = (-1 + sqrt(1 + a2)) / 2 with a2 = alpha(w)^2 tan^2(theta) =
  // (ax^2 wx^2 + ay^2 wy^2) / wz^2 [Heitz 2014, "Understanding the Masking-Shadowing Function in
  // Microfacet-Based BRDFs", JCGT 3(2), eq. 86 with the anisotropic alpha of its sec. 5.3; pbrt-v4,
  // sec. 9.6.2, eq. 9.19-9.20]; any w.z != 0 (even in w.z), evaluated as a2 / (2 (1 + sqrt(1 + a2)))
  // (no cancellation at small roughness or near normal incidence).
  double lambda(const DVec3& w) const {
    const double a2 = (ax * ax * w.x * w.x + ay * ay * w.y * w.y) / (w.z * w.z);
    return a2 / (2.0 * (1.0 + std::sqrt(1.0 + a2)));
  }
  // D(h) = 1 / (pi ax ay (hx^2/ax^2 + hy^2/ay^2 + hz^2)^2) of the unit half vector h [Walter et al.
  // 2007, eq. 33 (isotropic); Heitz 2014, eq. 85 (anisotropic); pbrt-v4, sec. 9.6.1, eq. 9.16].
  double distribution(const DVec3& h) const {
    const double e = h.x * h.x / (ax * ax) + h.y * h.y / (ay * ay) + h.z * h.z;
    return 1.0 / (M_PI * ax * ay * e * e);
  }
  // A visible normal for wo (wo.z > 0) [Heitz 2018, "Sampling the GGX Distribution of Visible
  // Normals", JCGT 7(4), listing 1]: stretch wo by (ax, ay) to the hemisphere configuration, sample a
  // point on the projected hemisphere, unstretch. Its density is D_wo(h) = G1(wo) max(0, wo.h) D(h) /
  // cos(theta_o) [eq. 3], G1(wo) = 1 / (1 + Lambda(wo)).
  DVec3 sample_visible_normal(const DVec3& wo, Vec2 u) const {
    const DVec3 vh = glm::normalize(DVec3(ax * wo.x, ay * wo.y, wo.z));
    const double lensq = vh.x * vh.x + vh.y * vh.y;
    const DVec3 t1 = lensq > 0.0 ? DVec3(-vh.y, vh.x, 0.0) / std::sqrt(lensq) : DVec3(1.0, 0.0, 0.0);
    const DVec3 t2 = glm::cross(vh, t1);
    const double r = std::sqrt(double(u.x)), phi = 2.0 * M_PI * double(u.y);
    const double p1 = r * std::cos(phi), s = 0.5 * (1.0 + vh.z);
    const double p2 = (1.0 - s) * std::sqrt(std::max(0.0, 1.0 - p1 * p1)) + s * r * std::sin(phi);
    const DVec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0, 1.0 - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(DVec3(ax * nh.x, ay * nh.y, std::max(0.0, nh.z)));
  }
};

}  // namespace rendeq
