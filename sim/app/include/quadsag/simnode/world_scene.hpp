#pragma once
// The render scene of a sim::World: the ground plus one primitive per visual shape, built once
// per loaded scene and re-posed before every render. The simulator's wrist camera, its
// third-person views (SimNode::RenderView) and the log viewer (tools/viz) all draw through this,
// so every picture of a world shows the same scene.
#include <vector>

#include "quadsag/render/scene.hpp"
#include "quadsag/sim/world.hpp"

namespace quadsag::simnode {

class WorldScene {
 public:
  // Rebuilds the primitives from the world's visuals (after World::Load).
  void Build(sim::World& world);
  // Moves every primitive to its visual's current pose; no allocation.
  void Update(sim::World& world);
  const render::Scene& scene() const { return scene_; }

 private:
  render::Scene scene_;
  std::vector<int> index_of_visual_;
};

}  // namespace quadsag::simnode
