#pragma once
// The UV sphere the mesh tests generate (as scripts/bench_mesh.py): a unit sphere of
// 2 * slices * (stacks - 1) triangles, two pole fans and quad bands, walked once. vert(x, y, z) is
// called for every vertex in order (the north pole, the rings from the top, the south pole);
// face(a, b, c) for every triangle with 0-based vertex indices, counter-clockwise seen from outside.
#include <cmath>
#include <cstdint>

namespace rendeq::test {

template <class Vert, class Face> void uv_sphere(int slices, int stacks, Vert&& vert, Face&& face) {
  vert(0.0, 1.0, 0.0);
  for (int i = 1; i < stacks; ++i)
    for (int j = 0; j < slices; ++j) {
      const double th = M_PI * i / stacks, ph = 2 * M_PI * j / slices;
      vert(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
    }
  vert(0.0, -1.0, 0.0);
  const auto south = std::uint32_t(1 + slices * (stacks - 1));
  auto v = [&](int i, int j) { return std::uint32_t(1 + i * slices + j % slices); };
  for (int j = 0; j < slices; ++j) face(0u, v(0, j + 1), v(0, j));
  for (int i = 0; i + 2 < stacks; ++i)
    for (int j = 0; j < slices; ++j) face(v(i, j), v(i, j + 1), v(i + 1, j + 1)), face(v(i, j), v(i + 1, j + 1), v(i + 1, j));
  for (int j = 0; j < slices; ++j) face(south, v(stacks - 2, j), v(stacks - 2, j + 1));
}

}  // namespace rendeq::test
