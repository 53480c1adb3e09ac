#pragma once
// Ceres refinement of one grasp's orientation: rotate the hand (a small rotation, regularised)
// so that the closing axis lines up with the contact normals it found.
#include <Eigen/Core>
#include <vector>

#include "hand_search.hpp"

namespace quadsag::grasping::internal {

// Returns false (and leaves *R_WG alone) without contacts or when the solver fails.
bool RefineOrientation(const std::vector<Contact>& contacts, int max_iterations,
                       Eigen::Matrix3d* R_WG);

}  // namespace quadsag::grasping::internal
