#include "batch_report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

namespace fs = std::filesystem;

namespace quadsag::run {
namespace {

using Flat = std::map<std::string, std::optional<std::string>>;

std::string Str(const Flat& kv, const char* key) {
  const auto it = kv.find(key);
  return it != kv.end() && it->second ? *it->second : std::string();
}

bool Has(const Flat& kv, const char* key) {
  const auto it = kv.find(key);
  return it != kv.end() && it->second;
}

std::string Q(const std::string& s) {
  return "\"" + JsonEscape(s) + "\"";
}

std::string Fmt(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

std::string Pct(double v) {
  return Fmt("%.1f", 100.0 * v);
}

std::string Bytes(double b) {
  if (b >= 1e9) return Fmt("%.2f GB", b / 1e9);
  if (b >= 1e6) return Fmt("%.1f MB", b / 1e6);
  if (b >= 1e3) return Fmt("%.1f kB", b / 1e3);
  return Fmt("%.0f B", b);
}

std::string IndexList(const std::vector<int>& v) {
  std::string out;
  for (std::size_t i = 0; i < v.size() && i < 20; ++i)
    out += (i ? ", " : "") + std::to_string(v[i]);
  if (v.size() > 20) out += ", ... (" + std::to_string(v.size()) + " in all)";
  return out;
}

std::string Link(const ReportInput& in, const BatchRow& r, const std::string& file) {
  const fs::path target = fs::absolute(fs::path(r.batch_dir) / file).lexically_normal();
  const fs::path base = fs::absolute(in.report_dir).lexically_normal();
  return target.lexically_relative(base).generic_string();
}

std::string Cell(const std::optional<double>& v) {
  return v ? Fmt("%.1f", *v) : "-";
}

std::string RateCells(const Rate& r) {
  std::string s = std::to_string(r.n) + " | " + std::to_string(r.k) + " | ";
  if (r.n == 0) return s + "- | -";
  s += Pct(static_cast<double>(r.k) / r.n) + " % | ";
  s += r.ci ? Pct(r.ci->lo) + " - " + Pct(r.ci->hi) + " %" : "-";
  return s;
}

// runs | fingers closed | displaced | share, for the attempts tables.
std::string AttemptCells(const Rate& r) {
  return std::to_string(r.attempt_runs) + " | " + std::to_string(r.closes) + " | " +
         std::to_string(r.displaced_closes) + " | " +
         (r.closes > 0 ? Pct(static_cast<double>(r.displaced_closes) / r.closes) + " %"
                       : std::string("-"));
}

void AddAttempts(Rate* rate, const RunRecord& run) {
  if (!run.closes_known) return;
  ++rate->attempt_runs;
  rate->closes += run.closes;
  rate->displaced_closes += run.displaced_closes;
}

std::vector<std::pair<std::string, int>> ByCount(const std::map<std::string, int>& m) {
  std::vector<std::pair<std::string, int>> v(m.begin(), m.end());
  std::stable_sort(v.begin(), v.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return v;
}

}  // namespace

std::string Fnv1aHex(const std::string& text) {
  uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string RowToJson(const BatchRow& r) {
  std::string j = ToJson(r.run);
  j.pop_back();  // the closing brace
  j += ",\"index\":" + std::to_string(r.index) + ",\"category\":" + Q(r.category) +
       ",\"class\":" + Q(r.object_class) + ",\"draw_seed\":" + std::to_string(r.draw_seed) +
       ",\"scenario_hash\":" + Q(r.scenario_hash) +
       ",\"log_bytes\":" + std::to_string(r.log_bytes) +
       ",\"log_kept\":" + (r.log_kept ? "true" : "false") + ",\"dir\":" + Q(r.dir) +
       ",\"clip\":" + (r.clip.empty() ? std::string("null") : Q(r.clip));
  return j + "}";
}

bool RowFromJson(const std::string& line, BatchRow* row) {
  Flat kv;
  BatchRow r;
  if (!ParseFlatJson(line, &kv) || !FromJson(line, &r.run) || !Has(kv, "index")) return false;
  char* end = nullptr;
  const std::string index = Str(kv, "index");
  r.index = static_cast<int>(std::strtol(index.c_str(), &end, 10));
  if (*end != '\0' || r.index < 0) return false;
  r.category = Str(kv, "category");
  r.object_class = Str(kv, "class");
  r.draw_seed = std::strtoull(Str(kv, "draw_seed").c_str(), nullptr, 10);
  r.scenario_hash = Str(kv, "scenario_hash");
  r.log_bytes = Has(kv, "log_bytes") ? std::strtoll(Str(kv, "log_bytes").c_str(), nullptr, 10) : -1;
  r.log_kept = Str(kv, "log_kept") == "true";
  r.dir = Str(kv, "dir");
  r.clip = Str(kv, "clip");
  *row = r;
  return true;
}

std::string MetaToJson(const BatchMeta& m) {
  std::string cats;
  for (const auto& c : m.categories) cats += (cats.empty() ? "" : ",") + c;
  return "{\"benchmark\":" + Q(m.benchmark) + ",\"benchmark_file\":" + Q(m.benchmark_file) +
         ",\"benchmark_hash\":" + Q(m.benchmark_hash) + ",\"categories\":" + Q(cats) +
         ",\"count\":" + std::to_string(m.count) + ",\"seed\":" + std::to_string(m.seed) +
         ",\"shard\":" + Q(std::to_string(m.shard_k) + "/" + std::to_string(m.shard_n)) +
         ",\"keep\":" + Q(m.keep) + ",\"wall_time\":" + Fmt("%.3f", m.wall_time) +
         ",\"command\":" + Q(m.command) + ",\"merged\":" + (m.merged ? "true" : "false") + "}";
}

bool MetaFromJson(const std::string& line, BatchMeta* meta, std::string* error) {
  Flat kv;
  if (!ParseFlatJson(line, &kv)) {
    *error = "not a JSON object";
    return false;
  }
  for (const char* key : {"benchmark", "benchmark_hash", "count", "seed", "shard"}) {
    if (!Has(kv, key)) {
      *error = std::string("no '") + key + "'";
      return false;
    }
  }
  BatchMeta m;
  m.benchmark = Str(kv, "benchmark");
  m.benchmark_file = Str(kv, "benchmark_file");
  m.benchmark_hash = Str(kv, "benchmark_hash");
  const std::string cats = Str(kv, "categories");
  for (std::size_t a = 0; a < cats.size();) {
    const std::size_t b = std::min(cats.find(',', a), cats.size());
    if (b > a) m.categories.push_back(cats.substr(a, b - a));
    a = b + 1;
  }
  m.count = std::atoi(Str(kv, "count").c_str());
  m.seed = std::strtoull(Str(kv, "seed").c_str(), nullptr, 10);
  if (!ParseShard(Str(kv, "shard"), &m.shard_k, &m.shard_n, error)) return false;
  m.keep = Str(kv, "keep");
  m.wall_time = std::strtod(Str(kv, "wall_time").c_str(), nullptr);
  m.command = Str(kv, "command");
  m.merged = Str(kv, "merged") == "true";
  *meta = m;
  return true;
}

bool ParseShard(const std::string& text, int* k, int* n, std::string* error) {
  const std::size_t slash = text.find('/');
  auto whole = [](const std::string& s, int* v) {
    if (s.empty() || s.size() > 6 || !std::all_of(s.begin(), s.end(), ::isdigit)) return false;
    *v = std::atoi(s.c_str());
    return true;
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), k) ||
      !whole(text.substr(slash + 1), n) || *n < 1 || *k < 1 || *k > *n) {
    *error = "a shard is K/N with 1 <= K <= N (e.g. 1/4), got '" + text + "'";
    return false;
  }
  return true;
}

std::vector<int> ShardIndices(int count, int k, int n) {
  std::vector<int> v;
  for (int i = 0; i < count; ++i)
    if (i % n == k - 1) v.push_back(i);
  return v;
}

std::optional<Interval> Wilson(int k, int n, double z) {
  if (n <= 0 || k < 0 || k > n) return std::nullopt;
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double center = (p + z2 / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  return Interval{std::max(0.0, center - half), std::min(1.0, center + half)};
}

std::optional<double> Percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double h = std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::string ReasonKind(const std::string& reason) {
  std::string out;
  for (std::size_t i = 0; i < reason.size();) {
    const bool starts_number =
        std::isdigit(static_cast<unsigned char>(reason[i])) ||
        ((reason[i] == '-' || reason[i] == '.') && i + 1 < reason.size() &&
         std::isdigit(static_cast<unsigned char>(reason[i + 1])) &&
         (i == 0 || !std::isalnum(static_cast<unsigned char>(reason[i - 1]))));
    const bool in_word =
        i > 0 && (std::isalpha(static_cast<unsigned char>(reason[i - 1])) || reason[i - 1] == '_');
    if (starts_number && !in_word) {
      ++i;
      while (i < reason.size() && (std::isdigit(static_cast<unsigned char>(reason[i])) ||
                                   (reason[i] == '.' && i + 1 < reason.size() &&
                                    std::isdigit(static_cast<unsigned char>(reason[i + 1])))))
        ++i;
      out += '#';
    } else {
      out += reason[i++];
    }
  }
  return out;
}

BatchStats ComputeStats(const std::vector<BatchRow>& rows,
                        const std::vector<std::string>& category_order) {
  BatchStats s;
  s.overall.name = "all";
  std::map<std::string, Rate> cats, classes;
  std::map<std::string, int> results, reasons;
  std::vector<double> grasp, rtf;
  for (const BatchRow& r : rows) {
    const bool ok = r.success();
    ++s.overall.n;
    s.overall.k += ok;
    if (r.run.result == "grasped") ++s.grasped;
    Rate& c = cats[r.category];
    ++c.n;
    c.k += ok;
    Rate& k = classes[r.object_class];
    ++k.n;
    k.k += ok;
    AddAttempts(&s.overall, r.run);
    AddAttempts(&c, r.run);
    AddAttempts(&k, r.run);
    if (!ok) {
      ++results[r.run.result];
      ++reasons[r.run.result + ": " + ReasonKind(r.run.reason)];
    }
    if (r.run.result == "grasped" && r.run.t_grasped) grasp.push_back(*r.run.t_grasped);
    if (r.run.rtf > 0) rtf.push_back(r.run.rtf);
    if (r.log_bytes >= 0) {
      s.all_bytes += r.log_bytes;
      s.all_sim_time += r.run.sim_time;
      ++s.all_logs;
      if (r.log_kept) {
        s.kept_bytes += r.log_bytes;
        s.kept_sim_time += r.run.sim_time;
        ++s.kept_logs;
      }
    }
  }
  s.overall.ci = Wilson(s.overall.k, s.overall.n);
  for (const auto& name : category_order) {
    const auto it = cats.find(name);
    Rate r = it != cats.end() ? it->second : Rate{};
    r.name = name;
    r.ci = Wilson(r.k, r.n);
    s.categories.push_back(r);
    if (it != cats.end()) cats.erase(it);
  }
  for (auto& [name, r] : cats) {
    r.name = name;
    r.ci = Wilson(r.k, r.n);
    s.categories.push_back(r);
  }
  for (auto& [name, r] : classes) {
    r.name = name;
    r.ci = Wilson(r.k, r.n);
    s.classes.push_back(r);
  }
  s.results = ByCount(results);
  s.reasons = ByCount(reasons);
  s.n_grasped_times = static_cast<int>(grasp.size());
  s.grasp_median = Percentile(grasp, 0.5);
  s.grasp_p90 = Percentile(grasp, 0.9);
  s.rtf_median = Median(rtf);
  return s;
}

std::string ReportTables(const BatchStats& s) {
  std::string o;
  o += "| | runs | successes | rate | 95 % interval (Wilson) |\n|---|---:|---:|---:|---|\n";
  o += "| **all** | " + RateCells(s.overall) + " |\n\n";
  o += "| category | runs | successes | rate | 95 % interval |\n|---|---:|---:|---:|---|\n";
  for (const Rate& r : s.categories) o += "| " + r.name + " | " + RateCells(r) + " |\n";
  o += "\n| class | runs | successes | rate | 95 % interval |\n|---|---:|---:|---:|---|\n";
  for (const Rate& r : s.classes) o += "| " + r.name + " | " + RateCells(r) + " |\n";
  o += "\nFailures by result:";
  if (s.results.empty()) o += " none";
  o += "\n\n";
  if (!s.results.empty()) {
    o += "| result | runs |\n|---|---:|\n";
    for (const auto& [name, n] : s.results) o += "| " + name + " | " + std::to_string(n) + " |\n";
    o += "\n| result: reason (numbers as #) | runs |\n|---|---:|\n";
    for (const auto& [name, n] : s.reasons) {
      std::string cell = name;
      std::replace(cell.begin(), cell.end(), '|', '/');
      o += "| " + cell + " | " + std::to_string(n) + " |\n";
    }
    o += "\n";
  }
  o += "Time to grasp (t_grasped, s of sim time, over the " + std::to_string(s.n_grasped_times) +
       " grasped runs): median " + Cell(s.grasp_median) + " s, 90th percentile " +
       Cell(s.grasp_p90) + " s.\n";
  const Rate& a = s.overall;
  o += "\nGrasp attempts (SAG_COMMAND: the fingers commanded closed on the grasp pose after a "
       "reach; displaced: the target more than 1 cm (3D, SIM_TRUTH) from where it was when that "
       "reach began):\n\n";
  o += AttemptsLine(a.closes, a.displaced_closes) + " (over " + std::to_string(a.attempt_runs) +
       " runs";
  if (a.attempt_runs < a.n)
    o += "; " + std::to_string(a.n - a.attempt_runs) + " without the counts left out";
  o += ").\n\n";
  o += "| category | runs | fingers closed | displaced > 1 cm | share "
       "|\n|---|---:|---:|---:|---:|\n";
  for (const Rate& r : s.categories) o += "| " + r.name + " | " + AttemptCells(r) + " |\n";
  o +=
      "\n| class | runs | fingers closed | displaced > 1 cm | share |\n|---|---:|---:|---:|---:|\n";
  for (const Rate& r : s.classes) o += "| " + r.name + " | " + AttemptCells(r) + " |\n";
  return o;
}

std::string ReportMarkdown(const ReportInput& in) {
  const BatchMeta& m = in.meta;
  const BatchStats s = ComputeStats(in.rows, m.categories);
  std::string o = "# Benchmark batch: " + m.benchmark + "\n\n";
  o += "- benchmark `" + m.benchmark_file + "` (hash " + m.benchmark_hash + "), " +
       std::to_string(m.count) + " runs drawn with seed " + std::to_string(m.seed) + "\n";
  if (m.merged) {
    o += "- merged from " + std::to_string(in.sources.size()) + " shard folders:";
    for (const auto& d : in.sources) {
      o += " `" +
           fs::absolute(d)
               .lexically_normal()
               .lexically_relative(fs::absolute(in.report_dir).lexically_normal())
               .generic_string() +
           "`";
    }
    o += "\n";
  } else if (m.shard_n > 1) {
    o += "- shard " + std::to_string(m.shard_k) + "/" + std::to_string(m.shard_n) +
         ": the indices i with i % " + std::to_string(m.shard_n) +
         " == " + std::to_string(m.shard_k - 1) + " (" + std::to_string(in.rows.size()) +
         " runs)\n";
  }
  if (!m.command.empty()) o += "- command: `" + m.command + "`\n";
  o += "- success: the run ended with its scenario's expected result (`grasped` unless the "
       "scenario says otherwise); grasped " +
       std::to_string(s.grasped) + "/" + std::to_string(s.overall.n) + "\n\n";
  o += "## Success\n\n" + ReportTables(s) + "\n";
  if (!in.success_png.empty()) o += "![success by category](" + in.success_png + ")\n\n";
  if (!in.grasp_png.empty()) o += "![time to grasp](" + in.grasp_png + ")\n\n";

  o += "## Cost\n\n";
  if (m.merged) {
    o += "- wall time: " + Fmt("%.0f", in.wall_time) + " s summed over the shards, the longest " +
         Fmt("%.0f", in.wall_time_max) + " s\n";
  } else {
    o += "- wall time of the batch: " + Fmt("%.0f", in.wall_time) + " s (" +
         Fmt("%.1f", in.wall_time / 60.0) + " min)\n";
  }
  o += "- disk used: " + Bytes(static_cast<double>(in.disk_bytes)) + " (logs kept: " + m.keep +
       ")\n";
  o += "- median real-time factor: " + (s.rtf_median ? Fmt("%.2f", *s.rtf_median) : "-") + "\n";
  if (s.all_logs > 0 && s.all_sim_time > 0) {
    o += "- a log costs " + Bytes(s.all_bytes / s.all_sim_time) + " per s of sim time (" +
         std::to_string(s.all_logs) +
         " logs measured before deletion: " + Bytes(static_cast<double>(s.all_bytes)) + " for " +
         Fmt("%.0f", s.all_sim_time) + " s)\n";
  }
  if (s.kept_logs > 0 && s.kept_sim_time > 0) {
    o += "- the " + std::to_string(s.kept_logs) +
         " kept logs: " + Bytes(static_cast<double>(s.kept_bytes)) + " for " +
         Fmt("%.0f", s.kept_sim_time) +
         " s of sim time = " + Bytes(s.kept_bytes / s.kept_sim_time) + " per s\n";
  } else {
    o += "- no log kept\n";
  }

  o += "\n## Failures\n\n";
  int failures = 0;
  for (const BatchRow& r : in.rows) {
    if (r.success()) continue;
    ++failures;
    char head[96];
    std::snprintf(head, sizeof(head), "%04d", r.index);
    o += "- **" + std::string(head) + "** [" + r.run.scenario + "](" + Link(in, r, r.dir) + ") (" +
         r.category + ", " + r.object_class + "): **" + r.run.result + "** at " +
         Fmt("%.2f", r.end_time()) + " s: " + r.run.reason;
    if (!r.clip.empty())
      o += " [clip](" + Link(in, r, r.clip) + ")";
    else if (!r.log_kept)
      o += " (log not kept)";
    o += "\n";
  }
  if (failures == 0) o += "None.\n";

  o += "\n## Runs\n\n| # | scenario | category | class | result | expected | found | grasped | "
       "closed / displaced | sim s | wall s | rtf | log |\n"
       "|---:|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const BatchRow& r : in.rows) {
    o += "| " + std::to_string(r.index) + " | [" + r.run.scenario + "](" + Link(in, r, r.dir) +
         ") | " + r.category + " | " + r.object_class + " | " + r.run.result + " | " +
         r.run.expected + " | " + Cell(r.run.t_found) + " | " + Cell(r.run.t_grasped) + " | " +
         (r.run.closes_known
              ? std::to_string(r.run.closes) + " / " + std::to_string(r.run.displaced_closes)
              : std::string("-")) +
         " | " + Fmt("%.1f", r.run.sim_time) + " | " + Fmt("%.1f", r.run.wall_time) + " | " +
         Fmt("%.2f", r.run.rtf) + " | " + (r.log_kept ? "kept " : "deleted ") +
         (r.log_bytes >= 0 ? Bytes(static_cast<double>(r.log_bytes)) : "-") + " |\n";
  }
  return o;
}

bool ReadBatchFolder(const std::string& dir, BatchFolder* out, std::string* error) {
  BatchFolder f;
  f.dir = fs::absolute(dir).lexically_normal().string();
  std::ifstream meta_in(f.dir + "/batch.json");
  if (!meta_in) {
    *error = dir + ": no batch.json (not a folder of `batch --benchmark`)";
    return false;
  }
  std::string line;
  std::getline(meta_in, line);
  std::string why;
  if (!MetaFromJson(line, &f.meta, &why)) {
    *error = dir + "/batch.json: " + why;
    return false;
  }
  std::ifstream rows_in(f.dir + "/batch.jsonl");
  if (!rows_in) {
    *error = dir + ": no batch.jsonl (the batch did not finish?)";
    return false;
  }
  int n = 0;
  while (std::getline(rows_in, line)) {
    ++n;
    if (line.empty()) continue;
    BatchRow r;
    if (!RowFromJson(line, &r)) {
      *error = dir + "/batch.jsonl: line " + std::to_string(n) + " is not a benchmark row";
      return false;
    }
    r.batch_dir = f.dir;
    f.rows.push_back(r);
  }
  *out = std::move(f);
  return true;
}

bool MergeShards(const std::vector<BatchFolder>& shards, BatchMeta* meta,
                 std::vector<BatchRow>* rows, std::string* error) {
  if (shards.empty()) {
    *error = "--merge: which shard folders?";
    return false;
  }
  const BatchFolder& a = shards.front();
  for (const BatchFolder& b : shards) {
    if (b.meta.merged) {
      *error = b.dir + " is a merged report already; merge the shard folders themselves";
      return false;
    }
    if (b.meta.benchmark != a.meta.benchmark || b.meta.benchmark_hash != a.meta.benchmark_hash) {
      *error = "shards of different benchmarks: " + a.dir + " is '" + a.meta.benchmark + "' (" +
               a.meta.benchmark_file + ", hash " + a.meta.benchmark_hash + "), " + b.dir + " is '" +
               b.meta.benchmark + "' (" + b.meta.benchmark_file + ", hash " +
               b.meta.benchmark_hash + ")";
      return false;
    }
    if (b.meta.count != a.meta.count) {
      *error = "shards of different counts: " + a.dir + " is of a " + std::to_string(a.meta.count) +
               "-run batch, " + b.dir + " of a " + std::to_string(b.meta.count) + "-run batch";
      return false;
    }
    if (b.meta.seed != a.meta.seed) {
      *error = "shards of different seeds: " + a.dir + " has seed " + std::to_string(a.meta.seed) +
               ", " + b.dir + " seed " + std::to_string(b.meta.seed);
      return false;
    }
    if (b.meta.shard_n != a.meta.shard_n) {
      *error = "shards of different splits: " + a.dir + " is shard " +
               std::to_string(a.meta.shard_k) + "/" + std::to_string(a.meta.shard_n) + ", " +
               b.dir + " shard " + std::to_string(b.meta.shard_k) + "/" +
               std::to_string(b.meta.shard_n);
      return false;
    }
  }
  const int count = a.meta.count, n = a.meta.shard_n;
  std::map<int, const BatchFolder*> shard_dir;
  for (const BatchFolder& b : shards) {
    const auto [it, fresh] = shard_dir.emplace(b.meta.shard_k, &b);
    if (!fresh) {
      *error = "overlapping shards: " + it->second->dir + " and " + b.dir + " are both shard " +
               std::to_string(b.meta.shard_k) + "/" + std::to_string(n);
      return false;
    }
  }
  std::map<int, const BatchFolder*> owner;
  std::vector<BatchRow> all;
  for (const BatchFolder& b : shards) {
    for (const BatchRow& r : b.rows) {
      if (r.index < 0 || r.index >= count || r.index % n != b.meta.shard_k - 1) {
        *error = b.dir + ": run index " + std::to_string(r.index) + " does not belong to shard " +
                 std::to_string(b.meta.shard_k) + "/" + std::to_string(n) + " of " +
                 std::to_string(count);
        return false;
      }
      const auto [it, fresh] = owner.emplace(r.index, &b);
      if (!fresh) {
        *error = "overlapping shards: run index " + std::to_string(r.index) + " is in both " +
                 it->second->dir + " and " + b.dir;
        return false;
      }
      all.push_back(r);
    }
  }
  std::map<int, std::vector<int>> missing;  // shard k -> its missing indices
  for (int i = 0; i < count; ++i)
    if (!owner.count(i)) missing[i % n + 1].push_back(i);
  if (!missing.empty()) {
    std::string e = "incomplete batch (" + std::to_string(count) + " runs):";
    for (const auto& [k, idx] : missing) {
      const std::string shard = "shard " + std::to_string(k) + "/" + std::to_string(n);
      if (shard_dir.count(k))
        e += " " + shard + " in " + shard_dir[k]->dir + " lacks indices " + IndexList(idx) +
             " (interrupted?);";
      else
        e += " " + shard + " is missing: indices " + IndexList(idx) + ";";
    }
    e.pop_back();
    *error = e;
    return false;
  }
  std::sort(all.begin(), all.end(),
            [](const BatchRow& x, const BatchRow& y) { return x.index < y.index; });
  BatchMeta m = a.meta;
  m.merged = true;
  m.shard_k = m.shard_n = 1;
  m.wall_time = 0;
  for (const BatchFolder& b : shards) {
    m.wall_time += b.meta.wall_time;
    if (b.meta.keep != m.keep) m.keep = "mixed";
  }
  *meta = m;
  *rows = std::move(all);
  return true;
}

int64_t DiskBytes(const std::string& dir) {
  int64_t total = 0;
  std::error_code ec;
  for (fs::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && !it->is_symlink(ec)) {
      const auto size = it->file_size(ec);
      if (!ec) total += static_cast<int64_t>(size);
    }
  }
  return total;
}

}  // namespace quadsag::run
