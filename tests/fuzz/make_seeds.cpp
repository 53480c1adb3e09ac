// Writes the binary seeds of the message targets into the build tree (generated, never
// committed): `quadsag_fuzz_make_seeds OUT_DIR` fills OUT_DIR/messages, OUT_DIR/lcm_decode and
// OUT_DIR/log with valid sample messages of every type (libs/bus sample_messages.hpp).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "log_io.hpp"
#include "message_types.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/lcmreflect/type_registry.hpp"
#include "quadsag/lcmreflect/wire_check.hpp"

namespace fs = std::filesystem;
namespace samples = quadsag::bus::samples;

namespace {

template <class Msg>
Msg Sample(int seed);
// clang-format off
template <> quadsag::robot_state_t Sample(int s) { return samples::RobotState(s); }
template <> quadsag::leg_command_t Sample(int s) { return samples::LegCommand(s); }
template <> quadsag::arm_command_t Sample(int s) { return samples::ArmCommand(s); }
template <> quadsag::base_command_t Sample(int s) { return samples::BaseCommand(s); }
// A small image: the seeds stay a few kB, the fuzzer grows them if it wants.
template <> quadsag::camera_frame_t Sample(int s) { return samples::CameraFrame(8, 6, s); }
template <> quadsag::detections_t Sample(int s) { return samples::Detections(s); }
template <> quadsag::detector_target_t Sample(int s) { return samples::DetectorTarget(s); }
template <> quadsag::grasp_request_t Sample(int s) { return samples::GraspRequest(s); }
template <> quadsag::grasp_candidates_t Sample(int s) { return samples::GraspCandidates(s); }
template <> quadsag::sag_command_t Sample(int s) { return samples::SagCommand(s); }
template <> quadsag::arm_status_t Sample(int s) { return samples::ArmStatus(s); }
template <> quadsag::bt_status_t Sample(int s) { return samples::BtStatus(s); }
template <> quadsag::heartbeat_t Sample(int s) { return samples::Heartbeat(s); }
template <> quadsag::sim_truth_t Sample(int s) { return samples::SimTruth(s); }
template <> quadsag::sim_control_t Sample(int s) { return samples::SimControl(s); }
template <> quadsag::estop_t Sample(int s) { return samples::Estop(s); }
// clang-format on

template <class Msg>
std::vector<uint8_t> Encode(const Msg& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

bool Write(const fs::path& path, uint8_t selector, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.put(static_cast<char>(selector));
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
  return static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: quadsag_fuzz_make_seeds OUT_DIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  for (const char* d : {"messages", "lcm_decode", "log"}) fs::create_directories(out / d);
  quadsag::lcmreflect::TypeRegistry registry;
  registry.AddDirectory(QUADSAG_LCMTYPES_DIR);
  registry.Finalize();
  const quadsag::lcmreflect::WireChecker checker(registry);
  std::vector<quadsag::replay::LogMessage> log;
  bool ok = true;
  for (int type = 0; type < quadsag::fuzz::kMessageTypeCount; ++type) {
    quadsag::fuzz::WithMessageType(type, [&](auto tag) {
      using Msg = decltype(tag);
      for (int seed = 1; seed <= 2; ++seed) {
        const std::vector<uint8_t> bytes = Encode(Sample<Msg>(seed));
        const std::string name = std::string(Msg::getTypeName()) + "_" + std::to_string(seed);
        ok = Write(out / "messages" / name, static_cast<uint8_t>(type), bytes) && ok;
        const int index = checker.FindType(static_cast<uint64_t>(Msg::getHash()));
        ok = index >= 0 && Write(out / "lcm_decode" / name, static_cast<uint8_t>(index), bytes) &&
             ok;
        log.push_back({1000 * seed, 0, Msg::getTypeName(), bytes});
      }
    });
  }
  std::string error;
  if (!quadsag::replay::WriteLog((out / "log" / "samples.lcmlog").string(), log, &error)) {
    std::cerr << error << "\n";
    ok = false;
  }
  if (!ok) std::cerr << "quadsag_fuzz_make_seeds: could not write every seed to " << out << "\n";
  return ok ? 0 : 1;
}
