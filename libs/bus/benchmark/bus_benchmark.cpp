// Bus latency and throughput on a real udpm LCM bus: encode + publish in one thread, receive +
// decode + validate in another (two LCM instances, as two processes would have).
// Run inside a private network namespace: tools/isolated build/libs/bus/bus_benchmark
// Counters: sent, received, drops, latency mean/p50/p99/max in microseconds, MB/s.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <thread>
#include <vector>

#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/loop.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/bus/wire.hpp"

namespace quadsag::bus {
namespace {

std::string BenchUrl() {
  // Big receive buffer so a 1.5 MB camera frame is not cut (the kernel clamps it to rmem_max).
  return ResolveLcmUrl("", "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608");
}

// Sends `count` messages at `rate_hz` (0 = as fast as possible), stamping utime with the
// monotonic send time; the receiver measures one-way latency on the same clock.
template <class Msg>
void RunStream(benchmark::State& state, Msg msg, double rate_hz, int count) {
  std::string error;
  auto tx_bus = Bus::Open(BenchUrl(), &error);
  auto rx_bus = Bus::Open(BenchUrl(), &error);
  if (!tx_bus || !rx_bus) {
    state.SkipWithError(error.c_str());
    return;
  }
  std::vector<double> latencies;
  latencies.reserve(count);
  std::atomic<int> received{0};
  Subscriber<Msg> sub(*rx_bus, "BENCH", 1000, [&](const Msg& m) {
    latencies.push_back(static_cast<double>(WallClockRate::NowMonotonicUs() - m.utime));
    ++received;
  });
  Publisher<Msg> pub(*tx_bus, "BENCH", msg.getEncodedSize());
  std::atomic<bool> done{false};
  std::thread rx([&] {
    while (!done.load() || rx_bus->Handle(0) > 0) rx_bus->Handle(20);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // let the receiver settle

  int sent = 0;
  const int64_t start = WallClockRate::NowMonotonicUs();
  for (auto _ : state) {
    WallClockRate rate(rate_hz > 0 ? rate_hz : 1.0);
    for (int i = 0; i < count; ++i) {
      msg.utime = WallClockRate::NowMonotonicUs();
      if (pub.Publish(msg)) ++sent;
      if (rate_hz > 0) rate.Wait();
    }
  }
  const int64_t send_end = WallClockRate::NowMonotonicUs();
  const int64_t deadline = send_end + 2000000;
  while (received.load() < sent && WallClockRate::NowMonotonicUs() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  done = true;
  rx.join();

  std::sort(latencies.begin(), latencies.end());
  const auto pct = [&](double p) {
    return latencies.empty() ? 0.0
                             : latencies[std::min(latencies.size() - 1,
                                                  static_cast<size_t>(p * latencies.size()))];
  };
  double sum = 0;
  for (double l : latencies) sum += l;
  const double seconds = static_cast<double>(send_end - start) * 1e-6;
  state.counters["sent"] = sent;
  state.counters["received"] = received.load();
  state.counters["drops"] =
      sent - received.load() +
      static_cast<double>(sub.counters().rejected + sub.counters().decode_errors);
  state.counters["lat_mean_us"] = latencies.empty() ? 0 : sum / latencies.size();
  state.counters["lat_p50_us"] = pct(0.50);
  state.counters["lat_p99_us"] = pct(0.99);
  state.counters["lat_max_us"] = latencies.empty() ? 0 : latencies.back();
  state.counters["msg_per_s"] = sent / seconds;
  state.counters["MB_per_s"] = sent * static_cast<double>(msg.getEncodedSize()) / seconds / 1e6;
}

void BM_RobotState1kHz(benchmark::State& state) {
  RunStream(state, samples::RobotState(), 1000.0, 3000);
}
void BM_RobotStateMaxRate(benchmark::State& state) {
  RunStream(state, samples::RobotState(), 0.0, 20000);
}
void BM_Camera424x240At30Hz(benchmark::State& state) {
  RunStream(state, samples::CameraFrame(424, 240), 30.0, 90);
}
void BM_Camera640x480At30Hz(benchmark::State& state) {
  RunStream(state, samples::CameraFrame(640, 480), 30.0, 90);
}
void BM_Camera640x480MaxRate(benchmark::State& state) {
  RunStream(state, samples::CameraFrame(640, 480), 0.0, 200);
}

// Encode cost alone, in-process (no socket).
void BM_EncodeRobotState(benchmark::State& state) {
  const robot_state_t msg = samples::RobotState();
  std::vector<uint8_t> buf(msg.getEncodedSize());
  for (auto _ : state) {
    benchmark::DoNotOptimize(msg.encode(buf.data(), 0, static_cast<int>(buf.size())));
    benchmark::ClobberMemory();
  }
}
void BM_DecodeValidateRobotState(benchmark::State& state) {
  const robot_state_t msg = samples::RobotState();
  std::vector<uint8_t> buf(msg.getEncodedSize());
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  robot_state_t out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(out.decode(buf.data(), 0, static_cast<int>(buf.size())));
    benchmark::DoNotOptimize(Validate(out, nullptr));
  }
}

// The schema check every subscriber runs before decoding (quadsag/bus/wire.hpp), alone and as
// part of the whole guarded decode, next to lcm-gen's decode without it: the cost per message of
// refusing malformed datagrams before they allocate.
template <class Msg>
void WireCheck(benchmark::State& state, const Msg& msg) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  const int type = WireTypeIndex(Msg::getHash());
  for (auto _ : state) benchmark::DoNotOptimize(CheckWire(type, buf.data(), buf.size(), nullptr));
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * buf.size()));
}
template <class Msg>
void Decode(benchmark::State& state, const Msg& msg, bool guarded) {
  std::vector<uint8_t> buf(msg.getEncodedSize());
  msg.encode(buf.data(), 0, static_cast<int>(buf.size()));
  Msg out = msg;  // sized like the message, as a subscriber's buffer is after the first
  for (auto _ : state) {
    if (guarded) {
      benchmark::DoNotOptimize(SafeDecode(buf.data(), buf.size(), &out, nullptr));
    } else {
      benchmark::DoNotOptimize(out.decode(buf.data(), 0, static_cast<int>(buf.size())));
    }
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * buf.size()));
}
void BM_WireCheckRobotState(benchmark::State& s) {
  WireCheck(s, samples::RobotState());
}
void BM_WireCheckCamera424x240(benchmark::State& s) {
  WireCheck(s, samples::CameraFrame());
}
void BM_WireCheckDetections(benchmark::State& s) {
  WireCheck(s, samples::Detections());
}
void BM_WireCheckHeartbeat(benchmark::State& s) {
  WireCheck(s, samples::Heartbeat());
}
void BM_DecodeRobotState(benchmark::State& s) {
  Decode(s, samples::RobotState(), false);
}
void BM_SafeDecodeRobotState(benchmark::State& s) {
  Decode(s, samples::RobotState(), true);
}
void BM_DecodeCamera424x240(benchmark::State& s) {
  Decode(s, samples::CameraFrame(), false);
}
void BM_SafeDecodeCamera424x240(benchmark::State& s) {
  Decode(s, samples::CameraFrame(), true);
}
void BM_DecodeDetections(benchmark::State& s) {
  Decode(s, samples::Detections(), false);
}
void BM_SafeDecodeDetections(benchmark::State& s) {
  Decode(s, samples::Detections(), true);
}

BENCHMARK(BM_EncodeRobotState);
BENCHMARK(BM_DecodeValidateRobotState);
BENCHMARK(BM_WireCheckRobotState);
BENCHMARK(BM_WireCheckCamera424x240);
BENCHMARK(BM_WireCheckDetections);
BENCHMARK(BM_WireCheckHeartbeat);
BENCHMARK(BM_DecodeRobotState);
BENCHMARK(BM_SafeDecodeRobotState);
BENCHMARK(BM_DecodeCamera424x240);
BENCHMARK(BM_SafeDecodeCamera424x240);
BENCHMARK(BM_DecodeDetections);
BENCHMARK(BM_SafeDecodeDetections);
BENCHMARK(BM_RobotState1kHz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RobotStateMaxRate)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Camera424x240At30Hz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Camera640x480At30Hz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Camera640x480MaxRate)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace quadsag::bus

BENCHMARK_MAIN();
