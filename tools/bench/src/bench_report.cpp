#include "bench_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>

namespace quadsag::bench {
namespace {

using nlohmann::json;

// Keys of a Google Benchmark entry that are not user counters.
bool IsReservedKey(const std::string& key) {
  static const char* kReserved[] = {"name",
                                    "family_index",
                                    "per_family_instance_index",
                                    "run_name",
                                    "run_type",
                                    "repetitions",
                                    "repetition_index",
                                    "threads",
                                    "iterations",
                                    "real_time",
                                    "cpu_time",
                                    "time_unit",
                                    "label",
                                    "error_occurred",
                                    "error_message",
                                    "aggregate_name",
                                    "aggregate_unit"};
  return std::find(std::begin(kReserved), std::end(kReserved), key) != std::end(kReserved);
}

double NanosecondsPer(const std::string& unit) {
  if (unit == "ns") return 1.0;
  if (unit == "us") return 1e3;
  if (unit == "ms") return 1e6;
  if (unit == "s") return 1e9;
  return 0.0;
}

// The run of `program` whose name is `prefix` or starts with `prefix` + "/" (Google Benchmark
// appends "/min_time:..", "/real_time" and the like).
const BenchmarkRun* Find(const std::map<std::string, std::vector<BenchmarkRun>>& all,
                         const std::string& program, const std::string& prefix) {
  const auto it = all.find(program);
  if (it == all.end()) return nullptr;
  for (const BenchmarkRun& r : it->second) {
    if (r.name == prefix || r.name.rfind(prefix + "/", 0) == 0) return &r;
  }
  return nullptr;
}

std::optional<double> Counter(const BenchmarkRun* run, const std::string& key) {
  if (run == nullptr || !run->error.empty()) return std::nullopt;
  const auto it = run->counters.find(key);
  if (it == run->counters.end()) return std::nullopt;
  return it->second;
}

// Why a row has no value: the program was not run, the benchmark is missing or failed.
std::string Missing(const std::map<std::string, std::vector<BenchmarkRun>>& all,
                    const std::string& program, const BenchmarkRun* run, const std::string& what) {
  if (all.find(program) == all.end()) return program + " not run";
  if (run == nullptr) return what + " not in " + program + "'s output";
  if (!run->error.empty()) return what + " failed: " + run->error;
  return what + " has no such counter";
}

std::string Fmt(double v) {
  char buf[32];
  const double a = std::fabs(v);
  std::snprintf(buf, sizeof(buf),
                a >= 100  ? "%.0f"
                : a >= 10 ? "%.1f"
                : a >= 1  ? "%.2f"
                          : "%.3f",
                v);
  return buf;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

bool ParseBenchmarkJson(const std::string& text, std::vector<BenchmarkRun>* runs,
                        std::string* error) {
  runs->clear();
  const json doc = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded()) {
    *error = "not JSON";
    return false;
  }
  if (!doc.is_object() || !doc.contains("benchmarks") || !doc["benchmarks"].is_array()) {
    *error = "no \"benchmarks\" array (not a Google Benchmark --benchmark_out file)";
    return false;
  }
  for (const json& b : doc["benchmarks"]) {
    if (!b.is_object() || !b.contains("name") || !b["name"].is_string()) {
      *error = "a benchmark entry without a name";
      return false;
    }
    if (b.value("run_type", std::string("iteration")) != "iteration") continue;
    BenchmarkRun r;
    r.name = b["name"].get<std::string>();
    r.label = b.value("label", std::string());
    if (b.value("error_occurred", false)) {
      r.error = b.value("error_message", std::string("(no message)"));
      runs->push_back(std::move(r));
      continue;
    }
    const double scale = NanosecondsPer(b.value("time_unit", std::string("ns")));
    if (scale == 0.0 || !b.contains("real_time") || !b["real_time"].is_number()) {
      *error = r.name + ": no real_time in a known time_unit";
      return false;
    }
    r.real_time_ns = b["real_time"].get<double>() * scale;
    for (const auto& [key, value] : b.items()) {
      if (!IsReservedKey(key) && value.is_number()) r.counters[key] = value.get<double>();
    }
    runs->push_back(std::move(r));
  }
  return true;
}

std::vector<double> PairLatencies(const std::vector<std::pair<int64_t, int64_t>>& requests,
                                  const std::vector<std::pair<int64_t, int64_t>>& answers) {
  std::map<int64_t, int64_t> asked;  // id -> first request time
  for (const auto& [id, t] : requests) asked.emplace(id, t);
  std::map<int64_t, int64_t> answered;  // id -> first answer time after its request
  for (const auto& [id, t] : answers) {
    const auto q = asked.find(id);
    if (q != asked.end() && t >= q->second) answered.emplace(id, t);
  }
  std::vector<double> ms;
  for (const auto& [id, t] : answered) ms.push_back(1e-3 * static_cast<double>(t - asked[id]));
  return ms;
}

std::optional<double> ParseReplaySpeed(const std::string& output) {
  static const std::regex kSpeed(R"(compared in [0-9.]+ s: ([0-9.]+)x real time)");
  std::smatch m;
  if (!std::regex_search(output, m, kSpeed)) return std::nullopt;
  return std::stod(m[1].str());
}

std::vector<Row> BuildRows(const std::map<std::string, std::vector<BenchmarkRun>>& b,
                           const GraphRun& graph) {
  std::vector<Row> rows;
  // A row from one counter of one benchmark, scaled.
  auto counter_row = [&](std::string figure, const std::string& program, const std::string& bench,
                         const std::string& key, double scale, std::string unit, AimKind kind,
                         double aim) {
    const BenchmarkRun* run = Find(b, program, bench);
    Row row{std::move(figure), program + " " + bench, std::nullopt, std::move(unit), kind, aim, ""};
    if (const auto v = Counter(run, key)) {
      row.value = *v * scale;
    } else {
      row.note = Missing(b, program, run, bench);
    }
    rows.push_back(std::move(row));
  };
  auto time_row = [&](std::string figure, const std::string& program, const std::string& bench,
                      double scale, std::string unit, AimKind kind, double aim) {
    const BenchmarkRun* run = Find(b, program, bench);
    Row row{std::move(figure), program + " " + bench, std::nullopt, std::move(unit), kind, aim, ""};
    if (run != nullptr && run->error.empty()) {
      row.value = run->real_time_ns * scale;
    } else {
      row.note = Missing(b, program, run, bench);
    }
    rows.push_back(std::move(row));
  };

  counter_row("BT tick, SAG step in search (mean)", "behavior_tick_benchmark",
              "BM_SagStep/approach:0", "mean_ns", 1e-3, "us", AimKind::kAtMost, 1.0);
  counter_row("BT tick, SAG step in approach (mean)", "behavior_tick_benchmark",
              "BM_SagStep/approach:1", "mean_ns", 1e-3, "us", AimKind::kAtMost, 1.0);

  {  // The arm: the worst p99 over its modes.
    Row row{"arm controller tick p99 (worst mode)",
            "arm_control_benchmark BM_*",
            std::nullopt,
            "us",
            AimKind::kAtMost,
            50.0,
            ""};
    std::string worst;
    for (const char* mode : {"BM_Search", "BM_ServoAlign", "BM_LookBack", "BM_GraspPose"}) {
      const BenchmarkRun* run = Find(b, "arm_control_benchmark", mode);
      const auto v = Counter(run, "p99_us");
      if (!v) {
        row.value.reset();
        row.note = Missing(b, "arm_control_benchmark", run, mode);
        break;
      }
      if (!row.value || *v > *row.value) {
        row.value = *v;
        worst = mode;
      }
    }
    if (row.value) row.note = "worst: " + worst;
    rows.push_back(std::move(row));
  }
  counter_row("trunk controller tick p99", "locomotion_benchmark", "BM_TrunkControllerTick",
              "p99_us", 1.0, "us", AimKind::kAtMost, 300.0);
  counter_row("detector, 424x240", "perception_benchmark", "BM_ColorDetector/424/240", "fps", 1.0,
              "fps", AimKind::kAtLeast, 500.0);
  counter_row("bus, ROBOT_STATE at 1 kHz: drops", "bus_benchmark", "BM_RobotState1kHz", "drops",
              1.0, "", AimKind::kAtMost, 0.0);
  counter_row("bus, ROBOT_STATE at 1 kHz: latency p99", "bus_benchmark", "BM_RobotState1kHz",
              "lat_p99_us", 1.0, "us", AimKind::kAtMost, 200.0);
  time_row("authenticated bus: seal + check a ROBOT_STATE", "auth_benchmark",
           "BM_SealCheckKeyedRobotState", 1e-3, "us", AimKind::kInfo, 0.0);
  time_row("authenticated bus: seal + check a 424x240 frame", "auth_benchmark",
           "BM_SealCheckKeyedCamera424x240", 1e-3, "us", AimKind::kInfo, 0.0);
  counter_row("physics, standing robot, 50 solver iterations (configs/sim)", "sim_world_benchmark",
              "BM_StandingStep/50", "rtf", 1.0, "x real time", AimKind::kAtLeast, 20.0);
  counter_row("physics, standing robot, 20 solver iterations", "sim_world_benchmark",
              "BM_StandingStep/20", "rtf", 1.0, "x real time", AimKind::kInfo, 0.0);
  counter_row("simulator node, no camera", "sim_node_benchmark", "BM_SimulatorNoCamera", "rtf", 1.0,
              "x real time", AimKind::kInfo, 0.0);
  counter_row("simulator node, 424x240 camera at 15 Hz", "sim_node_benchmark",
              "BM_SimulatorCamera424x240At15Hz", "rtf", 1.0, "x real time", AimKind::kInfo, 0.0);

  time_row("CAMERA encode, JPEG colour + PNG depth, 424x240", "camera_codec_benchmark",
           "BM_Encode/424/240", 1e-6, "ms", AimKind::kInfo, 0.0);
  time_row("CAMERA decode, JPEG colour + PNG depth, 424x240", "camera_codec_benchmark",
           "BM_Decode/424/240", 1e-6, "ms", AimKind::kInfo, 0.0);
  {  // Bytes of a compressed frame against the raw one.
    const BenchmarkRun* run = Find(b, "camera_codec_benchmark", "BM_Encode/424/240");
    Row row{"CAMERA frame compressed, 424x240 (textured)",
            "camera_codec_benchmark BM_Encode",
            std::nullopt,
            "kB",
            AimKind::kInfo,
            0.0,
            ""};
    const auto color = Counter(run, "color_kB"), depth = Counter(run, "depth_kB"),
               raw = Counter(run, "raw_kB");
    if (color && depth && raw) {
      row.value = *color + *depth;
      row.note = "raw " + Fmt(*raw) + " kB";
    } else {
      row.note = Missing(b, "camera_codec_benchmark", run, "BM_Encode/424/240");
    }
    rows.push_back(std::move(row));
  }

  {  // The grasp generator alone: the slowest scene at 424x240 (arguments scene/vga/threads).
    for (const int threads : {1, 2}) {
      Row row{"grasp generator alone, 424x240, " + std::to_string(threads) +
                  " thread(s) (slowest scene)",
              "grasping_benchmark BM_GraspRequest",
              std::nullopt,
              "ms",
              AimKind::kAtMost,
              20.0,
              ""};
      const auto it = b.find("grasping_benchmark");
      if (it == b.end()) row.note = "grasping_benchmark not run";
      std::string slowest;
      if (it != b.end()) {
        for (const BenchmarkRun& r : it->second) {
          if (r.name.rfind("BM_GraspRequest/", 0) != 0 || !r.error.empty()) continue;
          if (r.label.find("424x240") == std::string::npos ||
              r.label.find("threads=" + std::to_string(threads)) == std::string::npos)
            continue;
          const auto v = Counter(&r, "total");
          if (v && (!row.value || *v > *row.value)) {
            row.value = *v;
            slowest = r.label;
          }
        }
        row.note = row.value ? "slowest: " + slowest : "no 424x240 run in its output";
      }
      rows.push_back(std::move(row));
    }
  }

  const std::string demo = "lockstep run of the demo";
  auto graph_row = [&](std::string figure, std::optional<double> v, std::string unit, AimKind kind,
                       double aim, std::string note) {
    rows.push_back({std::move(figure), demo, v, std::move(unit), kind, aim,
                    v ? std::move(note) : "not measured (" + demo + " missing)"});
  };
  graph_row("whole graph in lockstep", graph.rtf, "x real time", AimKind::kAtLeast, 3.0,
            graph.result.empty() ? "" : "result: " + graph.result);
  std::optional<double> grasp_median, grasp_max;
  if (!graph.grasp_latency_ms.empty()) {
    grasp_median = Median(graph.grasp_latency_ms);
    grasp_max = *std::max_element(graph.grasp_latency_ms.begin(), graph.grasp_latency_ms.end());
  }
  const std::string n_requests = std::to_string(graph.grasp_latency_ms.size()) + " requests";
  graph_row("grasp in the graph, request to candidates (median)", grasp_median, "ms",
            AimKind::kAtMost, 30.0, n_requests);
  graph_row("grasp in the graph, request to candidates (max)", grasp_max, "ms", AimKind::kInfo, 0.0,
            n_requests);
  std::optional<double> log_rate;
  if (graph.log_bytes && graph.sim_time_s && *graph.sim_time_s > 0)
    log_rate = *graph.log_bytes / *graph.sim_time_s / 1e6;
  graph_row("log size per second of sim time", log_rate, "MB/s", AimKind::kAtMost, 1.0,
            graph.sim_time_s ? Fmt(*graph.sim_time_s) + " s of sim time" : "");
  for (const char* node : {"arm_controller", "trunk_controller"}) {
    const auto it = graph.replay_rtf.find(node);
    graph_row(std::string("replay of the ") + node,
              it == graph.replay_rtf.end() ? std::nullopt : std::optional<double>(it->second),
              "x real time", AimKind::kAtLeast, 100.0, "quadsag_replay on the demo's log");
  }
  return rows;
}

std::string Verdict(const Row& row) {
  if (!row.value || row.kind == AimKind::kInfo) return "";
  const bool met = row.kind == AimKind::kAtMost ? *row.value <= row.aim : *row.value >= row.aim;
  return met ? "met" : "MISSED";
}

std::string FormatTable(const std::vector<Row>& rows) {
  std::string out =
      "| figure | value | aim | verdict | source | note |\n|---|---|---|---|---|---|\n";
  int met = 0, missed = 0, absent = 0;
  for (const Row& r : rows) {
    const std::string value = r.value ? Fmt(*r.value) + (r.unit.empty() ? "" : " " + r.unit) : "-";
    std::string aim;
    if (r.kind != AimKind::kInfo)
      aim = std::string(r.kind == AimKind::kAtMost ? "<= " : ">= ") + Fmt(r.aim) +
            (r.unit.empty() ? "" : " " + r.unit);
    const std::string verdict = Verdict(r);
    if (verdict == "met") ++met;
    if (verdict == "MISSED") ++missed;
    if (r.kind != AimKind::kInfo && !r.value) ++absent;
    out += "| " + r.figure + " | " + value + " | " + aim + " | " + verdict + " | " + r.source +
           " | " + r.note + " |\n";
  }
  out += "\naims: " + std::to_string(met) + " met, " + std::to_string(missed) + " missed, " +
         std::to_string(absent) + " not measured\n";
  return out;
}

}  // namespace quadsag::bench
