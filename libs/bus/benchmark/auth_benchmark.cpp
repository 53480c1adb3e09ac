// The cost of the datagram trailer and of the authenticated bus per message, for a robot state
// (1 kHz) and a 424x240 camera frame: sealing (sequence, source and, keyed, HMAC-SHA256) on the
// sender's side and the check on every receiver's. Compare with BM_SafeDecode* in
// bus_benchmark (the decode every subscriber does anyway). No network needed.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/sample_messages.hpp"

namespace quadsag::bus {
namespace {

BusKey BenchKey() {
  BusKey k{};
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<uint8_t>(3 * i + 1);
  return k;
}

template <class Msg>
std::vector<uint8_t> Encoded(const Msg& m, std::size_t* payload) {
  *payload = static_cast<std::size_t>(m.getEncodedSize());
  std::vector<uint8_t> buf(*payload + kSignedTrailerBytes);
  m.encode(buf.data(), 0, static_cast<int>(*payload));
  return buf;
}

template <class Msg>
void SealBench(benchmark::State& state, const Msg& m, bool keyed) {
  std::size_t payload = 0;
  std::vector<uint8_t> buf = Encoded(m, &payload);
  BusAuth auth(0x1234, keyed ? std::optional<BusKey>(BenchKey()) : std::nullopt);
  std::unique_ptr<Mac> mac = keyed ? std::make_unique<Mac>(BenchKey()) : nullptr;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Seal(auth, mac.get(), "CH", buf.data(), payload, nullptr));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * payload));
}

template <class Msg>
void CheckBench(benchmark::State& state, const Msg& m, bool keyed) {
  std::size_t payload = 0;
  std::vector<uint8_t> buf = Encoded(m, &payload);
  const std::optional<BusKey> key = keyed ? std::optional<BusKey>(BenchKey()) : std::nullopt;
  BusAuth auth(0x1234, key);
  std::unique_ptr<Mac> mac = keyed ? std::make_unique<Mac>(BenchKey()) : nullptr;
  ChannelGuard guard("CH", key);
  std::size_t size = 0, out = 0;
  for (auto _ : state) {
    // A fresh sequence each time (outside the timing would cost more than it saves): what is
    // measured is one seal plus one check; BM_Seal* gives the seal alone.
    size = Seal(auth, mac.get(), "CH", buf.data(), payload, nullptr);
    benchmark::DoNotOptimize(guard.Check(buf.data(), size, WallClockUs(), &out, nullptr));
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * payload));
}

void BM_SealOpenRobotState(benchmark::State& s) { SealBench(s, samples::RobotState(), false); }
void BM_SealKeyedRobotState(benchmark::State& s) { SealBench(s, samples::RobotState(), true); }
void BM_SealCheckOpenRobotState(benchmark::State& s) {
  CheckBench(s, samples::RobotState(), false);
}
void BM_SealCheckKeyedRobotState(benchmark::State& s) {
  CheckBench(s, samples::RobotState(), true);
}
void BM_SealOpenCamera424x240(benchmark::State& s) { SealBench(s, samples::CameraFrame(), false); }
void BM_SealKeyedCamera424x240(benchmark::State& s) { SealBench(s, samples::CameraFrame(), true); }
void BM_SealCheckOpenCamera424x240(benchmark::State& s) {
  CheckBench(s, samples::CameraFrame(), false);
}
void BM_SealCheckKeyedCamera424x240(benchmark::State& s) {
  CheckBench(s, samples::CameraFrame(), true);
}

BENCHMARK(BM_SealOpenRobotState);
BENCHMARK(BM_SealKeyedRobotState);
BENCHMARK(BM_SealCheckOpenRobotState);
BENCHMARK(BM_SealCheckKeyedRobotState);
BENCHMARK(BM_SealOpenCamera424x240);
BENCHMARK(BM_SealKeyedCamera424x240)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SealCheckOpenCamera424x240);
BENCHMARK(BM_SealCheckKeyedCamera424x240)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace quadsag::bus

BENCHMARK_MAIN();
