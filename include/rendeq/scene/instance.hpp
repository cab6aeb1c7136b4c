#pragma once
// Instances of meshes (docs/meshes.md, "Instances"): their transforms and bounds.
#include <string>
#include "rendeq/scene/scene.hpp"

namespace rendeq {

// Sets in.to_world, in.inverse and in.cond from an affine 4x4 (column-major, glm); returns "" or why
// the transform cannot be an instance's (not affine, not finite, singular or nearly so).
std::string set_instance_transform(Instance& in, const glm::dmat4& m);

// The largest condition number an instance transform may have: beyond it, single-precision rays in
// the instance's space lose more than ~1e-1 of their digits (docs/meshes.md, "Instances").
inline constexpr double kMaxInstanceCondition = 1e6;

// A committed Embree triangle geometry that reads the mesh's positions and indices in place (shared
// buffers, no copies); the caller attaches and releases it. May grow the positions' capacity by one.
// `alpha`: the scene, when the mesh needs the alpha-mask filters (scene/alpha.hpp, mesh_needs_alpha).
RTCGeometry shared_triangle_geometry(RTCDevice device, Mesh& mesh, const Scene* alpha = nullptr);

// The world-space box of every instance (the transformed corners of each mesh's box); lo > hi if none.
void instance_bounds(const Scene& s, DVec3& lo, DVec3& hi);

}  // namespace rendeq
