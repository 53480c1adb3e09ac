#pragma once
// The run's figures as PNGs (in the spirit of the thesis' plots):
//   phases.png          behavior-tree phase over sim time (one band per phase)        BT_STATUS
//   image_error.png     target centre minus image centre (px x, y) and the normalised
//                       feature error norm, when the target is visible                ARM_STATUS
//   arm_base_frame.png  wrist and end-effector in the base frame: x-y top view, height ARM_STATUS
//   arm_world.png       wrist and end-effector in the world: x-y top view, height      ARM_STATUS +
//                                                                                      ROBOT_STATE
//   base_xy.png         base x-y in the world with heading arrows and the objects      ROBOT_STATE
//   target_lift.png     target lift and height over time                               SIM_TRUTH
// Time series have the phases shaded behind them. A figure whose channels are missing is
// skipped with a note.
#include <string>
#include <vector>

#include "quadsag/viz/run_log.hpp"

namespace quadsag::viz {

struct PlotsOptions {
  std::string out_dir;
  int width = 900;
};

struct PlotsReport {
  std::vector<std::string> files;  // written
  std::vector<std::string> notes;  // figures skipped and why
  double wall_s = 0;
};

// Writes every figure the log has data for. Returns false with *error set when the folder cannot
// be made, a file cannot be written, or the log has none of the channels any figure needs.
bool MakePlots(const RunLog& log, const PlotsOptions& options, PlotsReport* report,
               std::string* error);

}  // namespace quadsag::viz
