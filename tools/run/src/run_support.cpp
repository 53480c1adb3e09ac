#include "run_support.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>

namespace quadsag::run {
namespace {

// Sets `flag VALUE` in a command sequence: replaces the value when the flag is there, else
// appends both.
void SetFlag(YAML::Node command, const std::string& flag, const std::string& value) {
  for (std::size_t i = 0; i + 1 < command.size(); ++i) {
    if (command[i].as<std::string>() == flag) {
      command[i + 1] = value;
      return;
    }
  }
  command.push_back(flag);
  command.push_back(value);
}

YAML::Node RemoveFlags(const YAML::Node& command, const std::vector<std::string>& flags) {
  YAML::Node out(YAML::NodeType::Sequence);
  for (const auto& item : command) {
    const std::string s = item.as<std::string>();
    if (std::find(flags.begin(), flags.end(), s) == flags.end()) out.push_back(s);
  }
  return out;
}

std::string Num(double v, const char* fmt = "%.3f") {
  char buf[48];
  std::snprintf(buf, sizeof(buf), fmt, v);
  return buf;
}

std::string OptNum(const std::optional<double>& v) {
  return v ? Num(*v) : "null";
}

std::string Cell(const std::optional<double>& v) {
  return v ? Num(*v, "%.1f") : "-";
}

}  // namespace

bool DeriveGraph(const std::string& graph_file, const GraphOverrides& o, std::string* text,
                 std::string* error) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(graph_file);
  } catch (const YAML::Exception& e) {
    *error = graph_file + ": " + e.what();
    return false;
  }
  YAML::Node procs = root["processes"];
  if (!procs || !procs.IsSequence()) {
    *error = graph_file + ": no processes list";
    return false;
  }
  bool have_sim = false, have_supervisor = false;
  try {
    for (std::size_t i = 0; i < procs.size(); ++i) {
      YAML::Node p = procs[i];
      const std::string name = p["name"] ? p["name"].as<std::string>() : "";
      if (name == "sim") {
        YAML::Node cmd = RemoveFlags(p["command"], {"--lockstep", "--realtime"});
        SetFlag(cmd, "--scenario", o.scenario_path);
        if (o.seed) SetFlag(cmd, "--seed", std::to_string(*o.seed));
        cmd.push_back(o.realtime ? "--realtime" : "--lockstep");
        p["command"] = cmd;
        have_sim = true;
      } else if (name == "supervisor") {
        YAML::Node cmd = p["command"];
        SetFlag(cmd, "--target", o.target_class);
        if (!o.tree_path.empty()) SetFlag(cmd, "--tree", o.tree_path);
        have_supervisor = true;
      }
    }
  } catch (const YAML::Exception& e) {
    *error = graph_file + ": " + e.what();
    return false;
  }
  if (!have_sim || !have_supervisor) {
    *error = graph_file + ": a scenario run needs the processes 'sim' and 'supervisor'" +
             (have_sim ? "" : " (no 'sim')") + (have_supervisor ? "" : " (no 'supervisor')");
    return false;
  }
  YAML::Emitter emitter;
  emitter << root;
  *text = "# Written by quadsag_run from " + graph_file + " for this run.\n" +
          std::string(emitter.c_str()) + "\n";
  return true;
}

std::string JsonEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out;
}

std::string ToJson(const RunRecord& r) {
  auto str = [](const std::string& s) { return "\"" + JsonEscape(s) + "\""; };
  std::string j = "{\"scenario\":" + str(r.scenario) + ",\"result\":" + str(r.result);
  j += ",\"t_found\":" + OptNum(r.t_found) + ",\"t_aligned\":" + OptNum(r.t_aligned) +
       ",\"t_approached\":" + OptNum(r.t_approached) + ",\"t_grasped\":" + OptNum(r.t_grasped);
  j += ",\"sim_time\":" + Num(r.sim_time) + ",\"wall_time\":" + Num(r.wall_time);
  j += ",\"log\":" + (r.log.empty() ? std::string("null") : str(r.log));
  j += ",\"file\":" + str(r.file) + ",\"seed\":" + (r.seed ? std::to_string(*r.seed) : "null");
  j += ",\"expected\":" + str(r.expected) + ",\"pass\":" + (r.pass() ? "true" : "false");
  j += ",\"rtf\":" + Num(r.rtf) + ",\"max_lift\":" + Num(r.max_lift);
  if (r.closes_known)
    j += ",\"closes\":" + std::to_string(r.closes) +
         ",\"displaced_closes\":" + std::to_string(r.displaced_closes);
  j += ",\"reason\":" + str(r.reason);
  if (!r.video.empty()) j += ",\"video\":" + str(r.video);
  return j + "}";
}

bool ParseFlatJson(const std::string& line,
                   std::map<std::string, std::optional<std::string>>* out) {
  // Flat objects only: "key": string | number | true | false | null.
  std::map<std::string, std::optional<std::string>>& kv = *out;
  kv.clear();
  std::size_t i = line.find('{');
  if (i == std::string::npos) return false;
  ++i;
  auto skip = [&] {
    while (i < line.size() && (line[i] == ' ' || line[i] == ',')) ++i;
  };
  auto read_string = [&](std::string* s) {
    if (i >= line.size() || line[i] != '"') return false;
    for (++i; i < line.size() && line[i] != '"'; ++i) {
      if (line[i] == '\\' && i + 1 < line.size()) {
        const char e = line[++i];
        if (e == 'n')
          *s += '\n';
        else if (e == 't')
          *s += '\t';
        else if (e == 'u' && i + 4 < line.size()) {
          *s += static_cast<char>(std::strtol(line.substr(i + 1, 4).c_str(), nullptr, 16));
          i += 4;
        } else
          *s += e;
      } else {
        *s += line[i];
      }
    }
    if (i >= line.size()) return false;
    ++i;
    return true;
  };
  for (skip(); i < line.size() && line[i] != '}'; skip()) {
    std::string key;
    if (!read_string(&key)) return false;
    while (i < line.size() && line[i] == ' ') ++i;
    if (i >= line.size() || line[i] != ':') return false;
    ++i;
    while (i < line.size() && line[i] == ' ') ++i;
    if (i < line.size() && line[i] == '"') {
      std::string value;
      if (!read_string(&value)) return false;
      kv[key] = value;
    } else {
      const std::size_t end = line.find_first_of(",}", i);
      if (end == std::string::npos) return false;
      const std::string raw = line.substr(i, end - i);
      kv[key] = raw == "null" ? std::nullopt : std::optional<std::string>(raw);
      i = end;
    }
  }
  return i < line.size();
}

bool FromJson(const std::string& line, RunRecord* r) {
  std::map<std::string, std::optional<std::string>> kv;
  if (!ParseFlatJson(line, &kv)) return false;
  if (!kv.count("scenario") || !kv.count("result")) return false;
  auto s = [&](const char* k) { return kv.count(k) && kv[k] ? *kv[k] : std::string(); };
  auto d = [&](const char* k) -> std::optional<double> {
    if (!kv.count(k) || !kv[k]) return std::nullopt;
    return std::strtod(kv[k]->c_str(), nullptr);
  };
  *r = RunRecord{};
  r->scenario = s("scenario");
  r->file = s("file");
  r->result = s("result");
  r->expected = s("expected");
  r->reason = s("reason");
  r->log = s("log");
  r->video = s("video");
  if (kv.count("seed") && kv["seed"]) r->seed = std::strtoull(kv["seed"]->c_str(), nullptr, 10);
  r->t_found = d("t_found");
  r->t_aligned = d("t_aligned");
  r->t_approached = d("t_approached");
  r->t_grasped = d("t_grasped");
  r->sim_time = d("sim_time").value_or(0.0);
  r->wall_time = d("wall_time").value_or(0.0);
  r->rtf = d("rtf").value_or(0.0);
  r->max_lift = d("max_lift").value_or(0.0);
  // Older lines have no counts: 0, and known as unknown.
  r->closes_known = kv.count("closes") && kv["closes"];
  auto count = [&](const char* k) {
    return kv.count(k) && kv[k] ? static_cast<int>(std::strtol(kv[k]->c_str(), nullptr, 10)) : 0;
  };
  r->closes = count("closes");
  r->displaced_closes = count("displaced_closes");
  return true;
}

std::optional<double> Median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string BatchTable(const std::vector<RunRecord>& runs, double wall_s) {
  std::string out;
  char line[512];
  std::snprintf(line, sizeof(line), "%-3s %-28s %5s %-15s %-15s %7s %7s %7s %7s %7s %7s %5s\n", "#",
                "scenario", "seed", "result", "expected", "found", "aligned", "approach", "grasped",
                "sim_s", "wall_s", "rtf");
  out += line;
  int grasped = 0, passed = 0;
  std::map<std::string, int> results;
  std::vector<double> found, aligned, approached, grasp, rtf;
  int closes = 0, displaced = 0, unknown = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunRecord& r = runs[i];
    if (r.closes_known) {
      closes += r.closes;
      displaced += r.displaced_closes;
    } else {
      ++unknown;
    }
    std::snprintf(
        line, sizeof(line), "%-3zu %-28s %5s %-15s %-15s %7s %7s %7s %7s %7.1f %7.1f %5.2f\n",
        i + 1, r.scenario.c_str(), r.seed ? std::to_string(*r.seed).c_str() : "-", r.result.c_str(),
        r.expected.c_str(), Cell(r.t_found).c_str(), Cell(r.t_aligned).c_str(),
        Cell(r.t_approached).c_str(), Cell(r.t_grasped).c_str(), r.sim_time, r.wall_time, r.rtf);
    out += line;
    if (r.result == "grasped") ++grasped;
    if (r.pass()) ++passed;
    ++results[r.result];
    if (r.t_found) found.push_back(*r.t_found);
    if (r.t_aligned) aligned.push_back(*r.t_aligned);
    if (r.t_approached) approached.push_back(*r.t_approached);
    if (r.t_grasped) grasp.push_back(*r.t_grasped);
    if (r.rtf > 0) rtf.push_back(r.rtf);
  }
  const double n = runs.empty() ? 1.0 : static_cast<double>(runs.size());
  std::snprintf(line, sizeof(line),
                "\nsuccess rate (grasped): %d/%zu = %.0f %%; as expected: %d/%zu = %.0f %%\n",
                grasped, runs.size(), 100.0 * grasped / n, passed, runs.size(), 100.0 * passed / n);
  out += line;
  auto med = [](const char* name, const std::vector<double>& v) {
    const auto m = Median(v);
    char buf[128];
    std::snprintf(buf, sizeof(buf), "  %-10s %s s (n=%zu)\n", name,
                  m ? Num(*m, "%.1f").c_str() : "-", v.size());
    return std::string(buf);
  };
  out += "median sim time of each phase (runs that reached it):\n";
  out += med("found", found) + med("aligned", aligned) + med("approached", approached) +
         med("grasped", grasp);
  out += "results:";
  for (const auto& [name, count] : results) out += " " + name + " " + std::to_string(count);
  out += "\n" + AttemptsLine(closes, displaced);
  if (unknown > 0)
    out += " (" + std::to_string(unknown) + (unknown == 1 ? " run" : " runs") +
           " without the counts left out)";
  out += "\n";
  const auto m_rtf = Median(rtf);
  std::snprintf(line, sizeof(line), "median real-time factor %s; batch wall time %.0f s\n",
                m_rtf ? Num(*m_rtf, "%.2f").c_str() : "-", wall_s);
  out += line;
  return out;
}

std::string BatchCsv(const std::vector<RunRecord>& runs) {
  auto q = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
    return o + "\"";
  };
  auto c = [](const std::optional<double>& v) { return v ? Num(*v) : std::string(); };
  std::string out =
      "scenario,file,seed,result,expected,pass,t_found,t_aligned,t_approached,t_grasped,sim_time,"
      "wall_time,rtf,max_lift,reason,log,closes,displaced_closes\n";
  for (const RunRecord& r : runs) {
    out += q(r.scenario) + "," + q(r.file) + "," + (r.seed ? std::to_string(*r.seed) : "") + "," +
           r.result + "," + r.expected + "," + (r.pass() ? "1" : "0") + "," + c(r.t_found) + "," +
           c(r.t_aligned) + "," + c(r.t_approached) + "," + c(r.t_grasped) + "," + Num(r.sim_time) +
           "," + Num(r.wall_time) + "," + Num(r.rtf) + "," + Num(r.max_lift) + "," + q(r.reason) +
           "," + q(r.log) + "," +
           (r.closes_known ? std::to_string(r.closes) + "," + std::to_string(r.displaced_closes)
                           : std::string(",")) +
           "\n";
  }
  return out;
}

std::string AttemptsLine(int closes, int displaced_closes) {
  return "grasp attempts: " + std::to_string(closes) + " fingers closed, " +
         std::to_string(displaced_closes) + " of them (" +
         (closes > 0 ? Num(100.0 * displaced_closes / closes, "%.1f") : std::string("-")) +
         " %) on a target displaced more than 1 cm since the reach began";
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string Stamp() {
  char buf[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", std::localtime(&now));
  return buf;
}

int StartLauncher(const LauncherStart& s, std::string* error) {
  std::vector<std::string> args = {s.launcher, s.graph_file, "--run-dir",
                                   s.run_dir,  "--lcm-url",  s.lcm_url};
  if (s.record) args.push_back("--record");
  if (!s.key_file.empty()) {
    args.push_back("--key");
    args.push_back(s.key_file);
  }
  const pid_t pid = fork();
  if (pid < 0) {
    *error = std::string("fork: ") + std::strerror(errno);
    return -1;
  }
  if (pid == 0) {
    // Own process group: a terminal's Ctrl-C reaches the runner, which stops the graph in order.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    const int fd =
        open((s.run_dir + "/launch.log").c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (s.verbose) {
      dup2(STDERR_FILENO, STDOUT_FILENO);
    } else if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    if (chdir(s.repo_root.c_str()) != 0) _exit(126);
    ExecOrExit(args);
  }
  setpgid(pid, pid);
  return pid;
}

void ExecOrExit(std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(argv[0], argv.data());
  std::fprintf(stderr, "cannot start %s: %s\n", argv[0], std::strerror(errno));
  _exit(127);
}

}  // namespace quadsag::run
