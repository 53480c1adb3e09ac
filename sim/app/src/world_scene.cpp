#include "quadsag/simnode/world_scene.hpp"

namespace quadsag::simnode {
namespace {

render::Shape ToRenderShape(const sim::VisualShape& v) {
  switch (v.shape) {
    case sim::ShapeType::kSphere:
      return render::Shape::Sphere(v.size.x());
    case sim::ShapeType::kBox:
      return render::Shape::Box(0.5 * v.size);
    case sim::ShapeType::kCylinder:
      return render::Shape::Cylinder(v.size.x(), v.size.y());
    case sim::ShapeType::kCapsule:
      return render::Shape::Capsule(v.size.x(), v.size.y());
    case sim::ShapeType::kPlane:
      return render::Shape::GroundPlane(0.5, {110, 110, 105});
  }
  return render::Shape::Sphere(0.01);
}

}  // namespace

void WorldScene::Build(sim::World& world) {
  scene_.Clear();
  index_of_visual_.clear();
  render::Primitive ground;
  ground.shape = render::Shape::GroundPlane(0.5, {118, 118, 112});
  ground.color = {132, 132, 126};
  ground.id = 0;
  scene_.Add(ground);
  for (const auto& v : world.UpdateVisuals()) {
    render::Primitive p;
    p.shape = ToRenderShape(v);
    p.X_WP = v.X_WS;
    p.color = {v.color[0], v.color[1], v.color[2]};
    p.id = v.id;
    index_of_visual_.push_back(scene_.Add(p));
  }
}

void WorldScene::Update(sim::World& world) {
  const auto& visuals = world.UpdateVisuals();
  for (std::size_t i = 0; i < visuals.size() && i < index_of_visual_.size(); ++i)
    scene_.SetPose(index_of_visual_[i], visuals[i].X_WS);
}

}  // namespace quadsag::simnode
