#pragma once
// The message types every subscriber decodes, in one list: the fuzz target picks one with the
// first input byte and the seed tool writes samples in the same order.
#include <tuple>

#include "quadsag/bus/validate.hpp"

namespace quadsag::fuzz {

using MessageTypes =
    std::tuple<robot_state_t, leg_command_t, arm_command_t, base_command_t, camera_frame_t,
               detections_t, detector_target_t, grasp_request_t, grasp_candidates_t, sag_command_t,
               arm_status_t, bt_status_t, heartbeat_t, sim_truth_t, sim_control_t, estop_t>;
inline constexpr int kMessageTypeCount = std::tuple_size_v<MessageTypes>;

// Calls f(Msg{}) for the type at `index` (0..kMessageTypeCount-1).
template <class F, int I = 0>
void WithMessageType(int index, F&& f) {
  if constexpr (I < kMessageTypeCount) {
    if (index == I) {
      f(std::tuple_element_t<I, MessageTypes>{});
      return;
    }
    WithMessageType<F, I + 1>(index, std::forward<F>(f));
  }
}

}  // namespace quadsag::fuzz
