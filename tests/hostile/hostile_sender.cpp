// quadsag_hostile_sender: publishes malformed datagrams of one message type on one channel
// (tests/hostile/hostile_bytes.hpp: truncated, wrong fingerprint, garbage, bad string lengths,
// huge counts, NaN and 1e300 fields), cycling through them at a rate until stopped. The bus comes
// from LCM_DEFAULT_URL (the launcher sets it), so it only ever talks inside the graph's bus.
//   quadsag_hostile_sender --channel HEARTBEAT --type heartbeat_t [--rate 200] [--count N]
#include <signal.h>
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <string>

#include "quadsag/bus/malformed.hpp"
#include "quadsag/bus/sample_messages.hpp"

namespace {

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

std::map<std::string, std::vector<uint8_t>> Samples() {
  namespace s = quadsag::bus::samples;
  using quadsag::hostile::Encode;
  return {{"robot_state_t", Encode(s::RobotState())},
          {"leg_command_t", Encode(s::LegCommand())},
          {"arm_command_t", Encode(s::ArmCommand())},
          {"base_command_t", Encode(s::BaseCommand())},
          {"camera_frame_t", Encode(s::CameraFrame(4, 3))},
          {"detections_t", Encode(s::Detections())},
          {"detector_target_t", Encode(s::DetectorTarget())},
          {"grasp_request_t", Encode(s::GraspRequest())},
          {"grasp_candidates_t", Encode(s::GraspCandidates())},
          {"sag_command_t", Encode(s::SagCommand())},
          {"arm_status_t", Encode(s::ArmStatus())},
          {"bt_status_t", Encode(s::BtStatus())},
          {"heartbeat_t", Encode(s::Heartbeat())},
          {"sim_truth_t", Encode(s::SimTruth())},
          {"sim_control_t", Encode(s::SimControl())},
          {"estop_t", Encode(s::Estop())}};
}

}  // namespace

int main(int argc, char** argv) {
  std::string channel, type;
  double rate = 200;
  long count = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--channel")
      channel = argv[i + 1];
    else if (arg == "--type")
      type = argv[i + 1];
    else if (arg == "--rate")
      rate = std::atof(argv[i + 1]);
    else if (arg == "--count")
      count = std::atol(argv[i + 1]);
    else {
      std::fprintf(stderr, "quadsag_hostile_sender: unknown option '%s'\n", arg.c_str());
      return 2;
    }
  }
  const auto samples = Samples();
  const auto found = samples.find(type);
  if (channel.empty() || found == samples.end() || !(rate > 0 && rate <= 100000)) {
    std::fprintf(stderr,
                 "usage: quadsag_hostile_sender --channel CH --type TYPE_t [--rate HZ] "
                 "[--count N]\n");
    return 2;
  }
  signal(SIGTERM, OnSignal);
  signal(SIGINT, OnSignal);
  lcm::LCM lcm;
  if (!lcm.good()) {
    std::fprintf(stderr, "quadsag_hostile_sender: cannot open the LCM bus\n");
    return 3;
  }
  const auto other = samples.at(type == "robot_state_t" ? "leg_command_t" : "robot_state_t");
  const auto bad = quadsag::hostile::Malformed(found->second, other);
  const long period_ns = static_cast<long>(1e9 / rate);
  long sent = 0;
  for (size_t i = 0; !g_stop && (count < 0 || sent < count); ++i) {
    const auto& d = bad[i % bad.size()];
    lcm.publish(channel, d.bytes.data(), static_cast<unsigned>(d.bytes.size()));
    ++sent;
    timespec ts{0, period_ns};
    nanosleep(&ts, nullptr);
  }
  std::printf("quadsag_hostile_sender: sent %ld malformed %s datagrams on %s (%zu kinds)\n", sent,
              type.c_str(), channel.c_str(), bad.size());
  std::fflush(stdout);
  return 0;
}
