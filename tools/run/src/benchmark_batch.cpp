#include "benchmark_batch.hpp"

#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>
#include <stdexcept>

#include "batch_figures.hpp"
#include "batch_report.hpp"
#include "batch_runner.hpp"
#include "quadsag/scenario/benchmark.hpp"
#include "run_support.hpp"

namespace fs = std::filesystem;

namespace quadsag::run {

const char kBenchmarkUsage[] = R"(usage:
  quadsag_run batch --benchmark FILE --count N [--seed S] [--jobs J] [--out DIR]
                    [--keep all|failed|none] [--shard K/N] [--no-clips] [--realtime]
                    [--wall-timeout S]
  quadsag_run batch --merge DIR... [--out DIR]

--benchmark: draws N scenarios from the benchmark with batch seed S (default 1; the same S
gives the same draws on any machine), writes each to <out>/scenarios/, runs them J at a time
(default 1) into <out>/<index>-<category>/ and writes <out>/report.md (success overall, per
category and per class with 95 % Wilson intervals; failures by result and reason; time to
grasp; real-time factor; wall time; disk; the log cost per s of sim time), its PNG figures,
batch.jsonl (one row per run), batch.json (what the folder holds), batch.csv and summary.txt.
  --shard K/N   run only the indices i with i % N == K-1 (the draws are the whole batch's)
  --keep        which runs keep bus.lcmlog (default failed: the runs without their expected
                result); scenario.yaml, result.json and the process logs are always kept
  --no-clips    no clip per failure (else quadsag_viz video --from T-6 --to T+1 of each kept
                failure log, T the time the run ended)
--merge: one report from shard folders of one batch (same benchmark, count and seed, no
overlap, none missing), rows sorted by index; default --out $QUADSAG_RUN_ROOT/merged-<time>.
Exit status: 0 the batch ran to its end (whatever the results), 1 interrupted or an output
could not be written, 2 bad usage, benchmark file or shards.
)";

namespace {

std::atomic<bool> g_stop{false};
void OnStop(int) {
  g_stop = true;
}

class Usage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

double WallNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string DefaultOut(const std::string& prefix) {
  const char* root = std::getenv("QUADSAG_RUN_ROOT");
  return std::string(root && root[0] ? root : "runs") + "/" + prefix + "-" + Stamp();
}

bool WriteText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  return static_cast<bool>(out);
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int WholeNumber(const std::string& flag, const std::string& text, int lo) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v < lo || v > 1000000)
    throw Usage(flag + " needs a whole number >= " + std::to_string(lo) + ", got '" + text + "'");
  return static_cast<int>(v);
}

struct Options {
  std::string benchmark;
  std::vector<std::string> merge;
  bool merging = false;
  int count = 0;
  uint64_t seed = 1;
  int jobs = 1;
  std::string out;
  std::string keep = "failed";
  int shard_k = 1, shard_n = 1;
  bool clips = true;
  bool realtime = false;
  std::optional<double> wall_timeout_s;
};

Options Parse(const std::vector<std::string>& args) {
  Options o;
  bool have_count = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size() || (args[i + 1].size() > 1 && args[i + 1].rfind("--", 0) == 0))
        throw Usage(a + " needs a value");
      return args[++i];
    };
    if (a == "--benchmark") {
      o.benchmark = value();
    } else if (a == "--merge") {
      o.merging = true;
    } else if (a == "--count") {
      o.count = WholeNumber(a, value(), 1);
      have_count = true;
    } else if (a == "--seed") {
      const std::string v = value();
      char* end = nullptr;
      o.seed = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || v[0] == '-')
        throw Usage("--seed needs an integer >= 0, got '" + v + "'");
    } else if (a == "--jobs") {
      o.jobs = WholeNumber(a, value(), 1);
    } else if (a == "--out") {
      o.out = value();
    } else if (a == "--keep") {
      o.keep = value();
      if (o.keep != "all" && o.keep != "failed" && o.keep != "none")
        throw Usage("--keep is all, failed or none, got '" + o.keep + "'");
    } else if (a == "--shard") {
      std::string error;
      if (!ParseShard(value(), &o.shard_k, &o.shard_n, &error)) throw Usage("--shard: " + error);
    } else if (a == "--no-clips") {
      o.clips = false;
    } else if (a == "--realtime") {
      o.realtime = true;
    } else if (a == "--wall-timeout") {
      const std::string v = value();
      char* end = nullptr;
      const double s = std::strtod(v.c_str(), &end);
      if (v.empty() || *end != '\0' || !(s > 0))
        throw Usage("--wall-timeout needs a positive number, got '" + v + "'");
      o.wall_timeout_s = s;
    } else if (!a.empty() && a[0] == '-') {
      throw Usage("unknown flag '" + a + "' for a benchmark batch");
    } else if (o.merging) {
      o.merge.push_back(a);
    } else {
      throw Usage("a benchmark batch takes no scenario files (got '" + a + "')");
    }
  }
  if (o.merging) {
    if (!o.benchmark.empty()) throw Usage("--merge and --benchmark do not go together");
    if (o.merge.empty()) throw Usage("--merge: which shard folders?");
    return o;
  }
  if (!have_count) throw Usage("--benchmark needs --count N");
  return o;
}

std::string Resolve(const std::string& path, const BatchEnv& env) {
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path)) return path;
  const fs::path in_repo = fs::path(env.repo_root) / path;
  return fs::exists(in_repo) ? in_repo.lexically_normal().string() : path;
}

bool WriteReport(const ReportInput& in, const std::string& out_dir, std::string* report_file) {
  const BatchStats stats = ComputeStats(in.rows, in.meta.categories);
  ReportInput r = in;
  std::string error;
  if (DrawSuccessByCategory(stats, out_dir + "/success_by_category.png", &error))
    r.success_png = "success_by_category.png";
  else
    std::fprintf(stderr, "quadsag_run: the success figure failed: %s\n", error.c_str());
  if (DrawTimeToGrasp(in.rows, out_dir + "/time_to_grasp.png", &error))
    r.grasp_png = "time_to_grasp.png";
  else
    std::fprintf(stderr, "quadsag_run: the time-to-grasp figure failed: %s\n", error.c_str());
  *report_file = out_dir + "/report.md";
  std::printf("%s\n", ReportTables(stats).c_str());
  return WriteText(*report_file, ReportMarkdown(r));
}

// Deletes what a run not kept does not need: the bus log and videos.
void DropLargeFiles(const std::string& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string ext = e.path().extension().string();
    if (e.is_regular_file(ec) && (ext == ".lcmlog" || ext == ".avi" || ext == ".mp4"))
      fs::remove(e.path(), ec);
  }
}

int Merge(const Options& o, const BatchEnv& env) {
  const double wall_start = WallNow();
  std::vector<BatchFolder> shards;
  for (const auto& d : o.merge) {
    BatchFolder f;
    std::string error;
    if (!ReadBatchFolder(d, &f, &error)) {
      std::fprintf(stderr, "quadsag_run: --merge: %s\n", error.c_str());
      return 2;
    }
    shards.push_back(std::move(f));
  }
  ReportInput in;
  std::string error;
  if (!MergeShards(shards, &in.meta, &in.rows, &error)) {
    std::fprintf(stderr, "quadsag_run: --merge refused: %s\n", error.c_str());
    return 2;
  }
  const std::string out_dir =
      fs::absolute(o.out.empty() ? DefaultOut("merged") : o.out).lexically_normal().string();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  in.report_dir = out_dir;
  std::string jsonl;
  for (const BatchFolder& s : shards) {
    in.sources.push_back(s.dir);
    in.disk_bytes += DiskBytes(s.dir);
    in.wall_time += s.meta.wall_time;
    in.wall_time_max = std::max(in.wall_time_max, s.meta.wall_time);
  }
  for (const BatchRow& r : in.rows) {
    // The merged rows name their run folders from the merged folder.
    BatchRow m = r;
    auto rel = [&](const std::string& p) {
      return p.empty() ? p
                       : (fs::path(r.batch_dir) / p)
                             .lexically_normal()
                             .lexically_relative(out_dir)
                             .generic_string();
    };
    m.dir = rel(r.dir);
    m.clip = rel(r.clip);
    jsonl += RowToJson(m) + "\n";
  }
  in.meta.command = env.command;
  in.meta.wall_time = in.wall_time;
  std::string report;
  if (!WriteText(out_dir + "/batch.jsonl", jsonl) ||
      !WriteText(out_dir + "/batch.json", MetaToJson(in.meta) + "\n") ||
      !WriteReport(in, out_dir, &report)) {
    std::fprintf(stderr, "quadsag_run: cannot write the merged report into %s\n", out_dir.c_str());
    return 1;
  }
  std::printf("merged %zu shards (%zu runs) in %.1f s; report: %s\n", shards.size(), in.rows.size(),
              WallNow() - wall_start, report.c_str());
  return 0;
}

int Run(const Options& o, const BatchEnv& env) {
  const double wall_start = WallNow();
  const std::string file = Resolve(o.benchmark, env);
  scenario::Benchmark b;
  std::string error;
  if (!scenario::LoadBenchmark(file, &b, &error)) {
    std::fprintf(stderr, "quadsag_run: %s\n", error.c_str());
    return 2;
  }
  std::vector<scenario::DrawnScenario> drawn;
  if (!scenario::DrawBenchmark(b, o.count, o.seed, &drawn, &error)) {
    std::fprintf(stderr, "quadsag_run: %s\n", error.c_str());
    return 2;
  }
  BatchMeta meta;
  meta.benchmark = b.name;
  meta.benchmark_file = o.benchmark;
  meta.benchmark_hash = Fnv1aHex(ReadText(file));
  for (const auto& c : b.categories) meta.categories.push_back(c.name);
  meta.count = o.count;
  meta.seed = o.seed;
  meta.shard_k = o.shard_k;
  meta.shard_n = o.shard_n;
  meta.keep = o.keep;
  meta.command = env.command;

  const std::string out_dir = fs::absolute(o.out.empty() ? DefaultOut("batch-" + b.name) : o.out)
                                  .lexically_normal()
                                  .string();
  std::error_code ec;
  fs::create_directories(out_dir + "/scenarios", ec);
  if (ec) {
    std::fprintf(stderr, "quadsag_run: cannot create %s: %s\n", out_dir.c_str(),
                 ec.message().c_str());
    return 1;
  }
  // The shard's draws: scenario files and run folders.
  std::vector<BatchRow> rows;
  std::vector<RunJob> jobs;
  for (const int i : ShardIndices(o.count, o.shard_k, o.shard_n)) {
    const scenario::DrawnScenario& d = drawn.at(static_cast<std::size_t>(i));
    char stem[16];
    std::snprintf(stem, sizeof(stem), "%04d-", i);
    BatchRow r;
    r.index = i;
    r.category = d.category;
    r.object_class = d.object_class;
    r.draw_seed = d.seed;
    r.scenario_hash = Fnv1aHex(d.yaml);
    r.dir = std::string(stem) + d.category;
    r.batch_dir = out_dir;
    const std::string scenario_file = out_dir + "/scenarios/" + d.scenario.name + ".yaml";
    if (!WriteText(scenario_file, d.yaml)) {
      std::fprintf(stderr, "quadsag_run: cannot write %s\n", scenario_file.c_str());
      return 1;
    }
    jobs.push_back({scenario_file, std::nullopt, out_dir + "/" + r.dir, d.scenario.name});
    rows.push_back(r);
  }
  std::fprintf(stderr,
               "quadsag_run: benchmark %s: %zu of %d draws (seed %llu, shard %d/%d), %d at a "
               "time, logs kept: %s, into %s\n",
               b.name.c_str(), jobs.size(), o.count, static_cast<unsigned long long>(o.seed),
               o.shard_k, o.shard_n, o.jobs, o.keep.c_str(), out_dir.c_str());

  struct sigaction sa {};
  sa.sa_handler = OnStop;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);

  RunnerOptions ro;
  ro.self = env.self_dir + "/quadsag_run";
  ro.jobs = o.jobs;
  ro.realtime = o.realtime;
  ro.wall_timeout_s = o.wall_timeout_s;
  ro.interrupted = &g_stop;
  const std::string jsonl_file = out_dir + "/batch.jsonl";
  WriteText(jsonl_file, "");
  const std::vector<RunRecord> records = RunJobs(jobs, ro, [&](std::size_t j, RunRecord* rec) {
    BatchRow& r = rows[j];
    const std::string log = out_dir + "/" + r.dir + "/bus.lcmlog";
    std::error_code e;
    const auto size = fs::file_size(log, e);
    r.log_bytes = e ? -1 : static_cast<int64_t>(size);
    const bool keep = o.keep == "all" || (o.keep == "failed" && !rec->pass());
    if (!keep) {
      DropLargeFiles(out_dir + "/" + r.dir);
      rec->log.clear();
      rec->video.clear();
    }
    r.log_kept = keep && r.log_bytes >= 0;
    r.run = *rec;
    std::ofstream(jsonl_file, std::ios::app) << RowToJson(r) << "\n";  // as they end
  });
  rows.resize(records.size());
  for (std::size_t j = 0; j < records.size(); ++j) rows[j].run = records[j];

  // A clip around the end of each failure whose log is kept.
  const std::string viz = env.self_dir + "/quadsag_viz";
  std::vector<std::vector<std::string>> clips;
  std::vector<std::string> clip_logs;
  std::vector<std::size_t> clip_rows;
  for (std::size_t j = 0; o.clips && !g_stop && j < rows.size(); ++j) {
    const BatchRow& r = rows[j];
    if (r.success() || !r.log_kept) continue;
    const std::string dir = out_dir + "/" + r.dir;
    char from[32], to[32];
    std::snprintf(from, sizeof(from), "%.2f", std::max(0.0, r.end_time() - 6.0));
    std::snprintf(to, sizeof(to), "%.2f", r.end_time() + 1.0);
    clips.push_back({viz, "video", dir + "/bus.lcmlog", "--from", from, "--to", to, "--out",
                     dir + "/clip.avi", "--scenario", dir + "/scenario.yaml"});
    clip_logs.push_back(dir + "/clip.log");
    clip_rows.push_back(j);
  }
  if (!clips.empty() && !fs::exists(viz)) {
    std::fprintf(stderr, "quadsag_run: no %s: no failure clips (build quadsag_viz)\n", viz.c_str());
    clips.clear();
  }
  if (!clips.empty()) {
    std::fprintf(stderr, "quadsag_run: %zu failure clips, %d at a time\n", clips.size(), o.jobs);
    const std::vector<int> status = RunCommands(clips, clip_logs, o.jobs);
    for (std::size_t c = 0; c < clips.size(); ++c) {
      BatchRow& r = rows[clip_rows[c]];
      if (status[c] == 0 && fs::exists(out_dir + "/" + r.dir + "/clip.avi")) {
        r.clip = r.dir + "/clip.avi";
      } else {
        std::fprintf(stderr, "quadsag_run: the clip of %s failed (%s): %s\n",
                     r.run.scenario.c_str(),
                     status[c] < 0 ? "not started" : DescribeWaitStatus(status[c]).c_str(),
                     TailLines(clip_logs[c], 2).c_str());
      }
    }
  }

  meta.wall_time = WallNow() - wall_start;
  std::string jsonl;
  for (const BatchRow& r : rows) jsonl += RowToJson(r) + "\n";
  ReportInput in;
  in.meta = meta;
  in.rows = rows;
  in.report_dir = out_dir;
  in.wall_time = meta.wall_time;
  in.disk_bytes = DiskBytes(out_dir);
  const std::string table = BatchTable(records, meta.wall_time);
  std::string report;
  bool ok = WriteText(jsonl_file, jsonl) &&
            WriteText(out_dir + "/batch.json", MetaToJson(meta) + "\n") &&
            WriteText(out_dir + "/summary.txt", table) &&
            WriteText(out_dir + "/batch.csv", BatchCsv(records));
  ok = WriteReport(in, out_dir, &report) && ok;
  if (!ok) std::fprintf(stderr, "quadsag_run: cannot write the outputs into %s\n", out_dir.c_str());
  std::printf("wall time %.0f s, disk %.1f MB; report: %s\n", meta.wall_time,
              static_cast<double>(in.disk_bytes) / 1e6, report.c_str());
  if (g_stop || rows.size() < jobs.size()) {
    std::fprintf(stderr, "quadsag_run: interrupted after %zu of %zu runs\n", rows.size(),
                 jobs.size());
    return 1;
  }
  return ok ? 0 : 1;
}

}  // namespace

bool IsBenchmarkBatch(const std::vector<std::string>& args) {
  return std::find(args.begin(), args.end(), "--benchmark") != args.end() ||
         std::find(args.begin(), args.end(), "--merge") != args.end();
}

int BenchmarkBatchMain(const std::vector<std::string>& args, const BatchEnv& env) {
  try {
    const Options o = Parse(args);
    return o.merging ? Merge(o, env) : Run(o, env);
  } catch (const Usage& e) {
    std::fprintf(stderr, "quadsag_run: %s\n\n%s", e.what(), kBenchmarkUsage);
    return 2;
  }
}

}  // namespace quadsag::run
