// quadsag_bench_report: the table of `tools/sag bench` from the folder the script filled.
#include <sys/stat.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bench_report.hpp"
#include "log_io.hpp"
#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/channels.hpp"
#include "quadsag/bus/wire.hpp"
#include "quadsag/grasp_candidates_t.hpp"
#include "quadsag/grasp_request_t.hpp"

namespace quadsag::bench {
namespace {

constexpr char kUsage[] = R"(usage: quadsag_bench_report DIR [--out FILE]

Prints the table of tools/sag bench (Markdown): every figure with an aim, its value, the aim
and whether it is met. DIR holds what tools/bench/bench.sh wrote:
  <program>.json          a benchmark program's --benchmark_out (Google Benchmark JSON)
  run.json                the result line of a lockstep run of the demo (quadsag_run run)
  replay_<node>.txt       what quadsag_replay printed replaying that run's log
The run's bus.lcmlog (named in run.json) gives the log size and the grasp latencies.
  --out FILE   also write the table to FILE
Exit status: 0 table printed, 1 a file that cannot be read, 2 bad usage.
)";

bool ReadFile(const std::string& path, std::string* text, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": cannot open";
    return false;
  }
  std::ostringstream ss;
  ss << in.rdbuf();
  *text = ss.str();
  return true;
}

// GRASP_REQUEST and GRASP_CANDIDATES of a log as (request id, log time) pairs.
bool GraspLatencies(const std::string& log, std::vector<double>* ms, std::string* error) {
  std::vector<std::pair<int64_t, int64_t>> requests, answers;
  grasp_request_t request;
  grasp_candidates_t answer;
  const bool ok = replay::ForEachLogEvent(
      log,
      [&](int64_t timestamp, int64_t, const std::string& channel, const uint8_t* data,
          int32_t size) {
        const bool is_request = channel == bus::channels::kGraspRequest;
        if (!is_request && channel != bus::channels::kGraspCandidates) return true;
        const bus::Trailer trailer = bus::ParseTrailer(data, static_cast<std::size_t>(size));
        if (is_request && bus::SafeDecode(data, trailer.payload_size, &request, nullptr))
          requests.emplace_back(request.request_id, timestamp);
        if (!is_request && bus::SafeDecode(data, trailer.payload_size, &answer, nullptr))
          answers.emplace_back(answer.request_id, timestamp);
        return true;
      },
      error);
  *ms = PairLatencies(requests, answers);
  return ok;
}

int Main(int argc, char** argv) {
  std::string dir, out_path;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    }
    if (a == "--out" && i + 1 < argc) {
      out_path = argv[++i];
    } else if (!a.empty() && a[0] != '-' && dir.empty()) {
      dir = a;
    } else {
      std::fprintf(stderr, "quadsag_bench_report: unexpected argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (dir.empty()) {
    std::fputs(kUsage, stderr);
    return 2;
  }
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    std::fprintf(stderr, "quadsag_bench_report: %s: not a folder\n", dir.c_str());
    return 1;
  }
  std::map<std::string, std::vector<BenchmarkRun>> benchmarks;
  GraphRun graph;
  std::string error, text;
  int status = 0;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string path = entry.path().string();
    const std::string stem = entry.path().stem().string();
    const std::string ext = entry.path().extension().string();
    if (ext == ".json" && stem != "run") {
      std::vector<BenchmarkRun> runs;
      if (!ReadFile(path, &text, &error) || !ParseBenchmarkJson(text, &runs, &error)) {
        std::fprintf(stderr, "quadsag_bench_report: %s: %s\n", path.c_str(), error.c_str());
        status = 1;
        continue;
      }
      benchmarks[stem] = std::move(runs);
    } else if (ext == ".txt" && stem.rfind("replay_", 0) == 0) {
      if (!ReadFile(path, &text, &error)) {
        std::fprintf(stderr, "quadsag_bench_report: %s\n", error.c_str());
        status = 1;
        continue;
      }
      if (const auto speed = ParseReplaySpeed(text)) graph.replay_rtf[stem.substr(7)] = *speed;
    }
  }
  const std::string run_path = dir + "/run.json";
  if (fs::exists(run_path, ec)) {
    const bool read = ReadFile(run_path, &text, &error);
    const nlohmann::json run =
        read ? nlohmann::json::parse(text, nullptr, false) : nlohmann::json();
    if (!run.is_object()) {
      std::fprintf(stderr, "quadsag_bench_report: %s: not a run's JSON line\n", run_path.c_str());
      status = 1;
    } else {
      if (run.contains("rtf") && run["rtf"].is_number()) graph.rtf = run["rtf"].get<double>();
      if (run.contains("sim_time") && run["sim_time"].is_number())
        graph.sim_time_s = run["sim_time"].get<double>();
      if (run.contains("result") && run["result"].is_string())
        graph.result = run["result"].get<std::string>();
      const std::string log = run.value("log", std::string());
      struct stat st {};
      if (!log.empty() && stat(log.c_str(), &st) == 0) {
        graph.log_bytes = static_cast<double>(st.st_size);
        if (!GraspLatencies(log, &graph.grasp_latency_ms, &error))
          std::fprintf(stderr, "quadsag_bench_report: warning: %s\n", error.c_str());
      } else {
        std::fprintf(stderr, "quadsag_bench_report: warning: the run's log '%s' is missing\n",
                     log.c_str());
      }
    }
  }
  const std::string table = FormatTable(BuildRows(benchmarks, graph));
  std::fputs(table.c_str(), stdout);
  if (!out_path.empty()) {
    std::ofstream out(out_path);
    out << table;
    if (!out) {
      std::fprintf(stderr, "quadsag_bench_report: %s: cannot write\n", out_path.c_str());
      return 1;
    }
  }
  return status;
}

}  // namespace
}  // namespace quadsag::bench

int main(int argc, char** argv) {
  return quadsag::bench::Main(argc, argv);
}
