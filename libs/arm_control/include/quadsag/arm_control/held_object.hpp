#pragma once
// Whether the gripper holds an object, from the fingers alone (the driver reports the opening
// and, while the fingers stall, the grip force). Closing fingers that stopped short of closed
// hold something; moving ones only push. "Stopped": within settle_speed * settle_time of where
// they were when they last moved, which tolerates the contact's jitter. Once holding, slips
// smaller than the object keep it held: only an open command or fingers closed past
// min_opening release it.
namespace quadsag::arm_control {

struct HeldObjectOptions {
  double min_opening = 0.005;   // m: closed but wider than this holds something ...
  double settle_time = 0.1;     // s ... once the fingers stopped for this long
  double settle_speed = 0.005;  // m/s
  double min_force = 1.0;       // N reported while stalled
};

class HeldObjectDetector {
 public:
  // One control tick: `closing` is the gripper command, opening (m) and force (N) the state.
  bool Update(bool closing, double opening, double force, double dt,
              const HeldObjectOptions& options) {
    const bool gripping = closing && opening > options.min_opening;
    const double band = options.settle_speed * options.settle_time;
    if (!closing || still_opening_ < 0 || (opening - still_opening_) > band ||
        (still_opening_ - opening) > band) {
      still_opening_ = opening;  // the fingers moved: start over here
      settled_s_ = 0;
    } else {
      settled_s_ += dt;
    }
    holding_ =
        gripping &&
        (holding_ || (force > options.min_force && settled_s_ >= options.settle_time - 1e-9));
    return holding_;
  }
  bool holding() const { return holding_; }

 private:
  double still_opening_ = -1;  // where the closing fingers last moved
  double settled_s_ = 0;       // how long they have been still
  bool holding_ = false;       // latched once they settled on something
};

}  // namespace quadsag::arm_control
