// quadsag_replay: log replay as a regression test (see tools/replay/README.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "log_io.hpp"
#include "quadsag/bus/channels.hpp"
#include "replay.hpp"
#include "run_settings.hpp"
#include "types_dir.hpp"

namespace quadsag::replay {
namespace {

constexpr char kUsage[] = R"(usage:
  quadsag_replay replay LOG --node NODE [--from S] [--to S] [--tolerance FILE] [--update]
                 [--config FILE] [--robot FILE] [--tree FILE] [--target CLASS]
                 [--grasp-class CLASS] [--types DIR] [--quiet]
  quadsag_replay compare LOG RECORDED --node NODE [--from S] [--to S] [--tolerance FILE]
                 [--types DIR] [--quiet]
  quadsag_replay trim LOG OUT --node NODE [--to S]
  quadsag_replay channels --node NODE

replay   feeds the node's logged inputs, in log order, to the process' own node class on an
         in-process bus and compares every field of every output with the logged outputs.
         The node runs from the first state it answered in the log; --from/--to (robot time,
         s) limit the comparison (and the replay ends after --to).
         --update rewrites LOG with the replayed outputs (after an intended change) and
         prints what moved.
compare  compares the node's outputs in RECORDED (a live replay's recording) with LOG.
channels prints the node's input and output channels as two regular expressions (for
         lcm-logplayer -e and lcm-logger -c in a live replay).
trim     writes the node's inputs and outputs up to --to into OUT, with only the ROBOT_STATE
         messages the node answered, and of the repeated first state only the last 10 (how
         the golden logs in tests/data are made; replaying them shows the trim changed
         nothing).

NODE is trunk_controller|arm_controller|supervisor. The tolerance file is YAML:
  default: 1.0e-9                   # absolute, every field
  fields: {"ARM_COMMAND.tau_ff[*]": 1.0e-6}   # CHANNEL.field, '*' wildcard, longest wins
--config/--robot/--tree/--target/--grasp-class are the process' own options. Those not given
are taken from the run: the command line of process NODE in graph.yaml beside LOG (what
quadsag_run writes into a run folder); without one, the project's configs.
Exit status: 0 match, 1 divergence, 2 bad usage or input.
)";

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Args {
  std::string command;
  std::vector<std::string> files;
  std::string node, tolerance_path, types_dir;
  ReplayOptions replay;
  bool update = false, quiet = false, window = false;
};

double ParseSeconds(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v)) {
    throw UsageError(flag + " needs a time in seconds, got '" + text + "'");
  }
  return v;
}

Args Parse(int argc, char** argv) {
  Args a;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) throw UsageError("missing command");
  a.command = args[0];
  if (a.command == "-h" || a.command == "--help") throw UsageError("");
  if (a.command != "replay" && a.command != "compare" && a.command != "trim" &&
      a.command != "channels") {
    throw UsageError("unknown command '" + a.command + "'");
  }
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value");
      return args[++i];
    };
    NodeSettings& s = a.replay.settings;
    if (arg == "-h" || arg == "--help")
      throw UsageError("");
    else if (arg == "--node")
      a.node = value();
    else if (arg == "--from")
      a.replay.from_s = ParseSeconds(arg, value()), a.window = true;
    else if (arg == "--to")
      a.replay.to_s = ParseSeconds(arg, value()), a.window = true;
    else if (arg == "--tolerance")
      a.tolerance_path = value();
    else if (arg == "--update")
      a.update = true;
    else if (arg == "--quiet")
      a.quiet = true;
    else if (arg == "--types")
      a.types_dir = value();
    else if (arg == "--config")
      s.config_path = value();
    else if (arg == "--robot")
      s.robot_path = value();
    else if (arg == "--tree")
      s.tree_path = value();
    else if (arg == "--target")
      s.target_class = value();
    else if (arg == "--grasp-class")
      s.grasp_class = value();
    else if (!arg.empty() && arg[0] == '-')
      throw UsageError("unknown option '" + arg + "'");
    else
      a.files.push_back(arg);
  }
  const std::size_t want = a.command == "replay" ? 1 : a.command == "channels" ? 0 : 2;
  if (a.files.size() != want) {
    throw UsageError(a.command + " takes " + std::to_string(want) + " file(s), got " +
                     std::to_string(a.files.size()));
  }
  if (a.node.empty()) throw UsageError("missing --node " + NodeNames());
  if (FindNode(a.node) == nullptr) {
    throw UsageError("unknown node '" + a.node + "' (one of " + NodeNames() + ")");
  }
  if (a.update && a.command != "replay") throw UsageError("--update is for replay only");
  if (a.update && a.window) throw UsageError("--update rewrites the whole log: no --from/--to");
  return a;
}

int Report(const ReplayResult& r, const Args& a, const char* what) {
  std::fputs(FormatReport(r.report, a.quiet).c_str(), stdout);
  if (r.report.Diverged()) {
    std::printf("%s %s: DIVERGED; first: %s\n", what, a.node.c_str(),
                r.report.FirstDivergence().c_str());
    return 1;
  }
  std::printf("%s %s: every output matches\n", what, a.node.c_str());
  return 0;
}

constexpr int64_t kStartCopies = 10;

int Trim(const Args& a, const NodeSpec& node) {
  std::string error;
  OutputsByChannel outputs;
  NodeStart start;
  if (!ReadOutputs(a.files[0], node, &outputs, &error) ||
      !FindNodeStart(a.files[0], node, &start, &error)) {
    throw std::runtime_error(error);
  }
  std::set<int64_t> answered;
  for (const OutputMessage& m : outputs[node.tick_output]) answered.insert(m.utime);
  if (answered.empty()) {
    throw std::runtime_error(a.files[0] + ": no " + node.tick_output + ": nothing to keep");
  }
  // Copies of the first state: those the node never saw, and all but the last few it answered
  // (the lockstep simulator repeats its first state until every process is up).
  const int64_t keep_copies = std::min<int64_t>(kStartCopies, start.answers);
  int64_t to_skip = start.copies - keep_copies;
  int64_t answers_to_skip = start.answers - keep_copies;
  const int64_t to = std::isfinite(a.replay.to_s) ? std::llround(a.replay.to_s * 1e6)
                                                  : std::numeric_limits<int64_t>::max();
  std::vector<LogMessage> kept;
  bool done = false;
  auto keep = [&](const std::vector<std::string>& list, const std::string& c) {
    return std::find(list.begin(), list.end(), c) != list.end();
  };
  if (!ForEachLogEvent(
          a.files[0],
          [&](int64_t timestamp, int64_t, const std::string& channel, const uint8_t* data,
              int32_t size) {
            int64_t utime = 0;
            if (channel == bus::channels::kRobotState &&
                PeekUtime(data, static_cast<std::size_t>(size), &utime)) {
              if (utime > to) done = true;
              if (done) return false;
              if (answered.count(utime) == 0) return true;
              if (utime == start.utime && to_skip > 0) {
                --to_skip;
                return true;
              }
            }
            if (!keep(node.inputs, channel) && !keep(node.outputs, channel)) return true;
            if (channel == node.tick_output && answers_to_skip > 0 &&
                PeekUtime(data, static_cast<std::size_t>(size), &utime) && utime == start.utime) {
              --answers_to_skip;
              return true;
            }
            // Outputs answering states beyond the window go too.
            if (keep(node.outputs, channel) &&
                PeekUtime(data, static_cast<std::size_t>(size), &utime) && utime > to) {
              return true;
            }
            kept.push_back({timestamp, 0, channel, std::vector<uint8_t>(data, data + size)});
            return true;
          },
          &error)) {
    throw std::runtime_error(error);
  }
  if (!WriteLog(a.files[1], kept, &error)) throw std::runtime_error(error);
  std::printf("trim %s: %zu events into %s\n", node.name.c_str(), kept.size(), a.files[1].c_str());
  return 0;
}

int Run(int argc, char** argv) {
  const Args a = Parse(argc, argv);
  const NodeSpec& node = *FindNode(a.node);
  if (a.command == "trim") return Trim(a, node);
  if (a.command == "channels") {
    auto regex = [](const std::vector<std::string>& list) {
      std::string text;
      for (const std::string& c : list) text += (text.empty() ? "" : "|") + c;
      return "^(" + text + ")$";
    };
    std::printf("%s\n%s\n", regex(node.inputs).c_str(), regex(node.outputs).c_str());
    return 0;
  }
  ReplayOptions options = a.replay;
  std::string error;
  if (a.command == "replay") {  // the node as the run started it (options given here win)
    std::vector<std::string> notes;
    if (!FillSettingsFromRun(a.files[0], a.node, &options.settings, &notes, &error)) {
      throw std::runtime_error(error);
    }
    for (const std::string& note : notes) std::printf("options: %s\n", note.c_str());
  }
  if (!a.tolerance_path.empty() && !LoadTolerances(a.tolerance_path, &options.tolerances, &error)) {
    throw std::runtime_error(error);
  }
  std::string types_from;
  const lcmreflect::TypeRegistry types = logtools::LoadTypes(a.types_dir, &types_from);
  ReplayResult result;
  if (a.command == "compare") {
    OutputsByChannel recorded;
    if (!ReadOutputs(a.files[0], node, &result.expected, &error) ||
        !ReadOutputs(a.files[1], node, &recorded, &error)) {
      throw std::runtime_error(error);
    }
    if (result.expected[node.tick_output].empty()) {
      throw std::runtime_error(a.files[0] + ": no " + node.tick_output + " to compare with");
    }
    if (recorded[node.tick_output].empty()) {
      throw std::runtime_error(a.files[1] + ": no " + node.tick_output +
                               " recorded: was the node running and on the same bus?");
    }
    ComparisonOptions compare;
    compare.from_utime = std::isfinite(options.from_s) ? std::llround(options.from_s * 1e6)
                                                       : std::numeric_limits<int64_t>::min();
    compare.to_utime = std::isfinite(options.to_s) ? std::llround(options.to_s * 1e6)
                                                   : std::numeric_limits<int64_t>::max();
    compare.repeats_allowed = node.repeats_allowed;
    result.report =
        Compare(types, options.tolerances, node.outputs, result.expected, recorded, compare);
    return Report(result, a, "compare");
  }
  if (!Replay(a.files[0], node, options, types, a.update, &result, &error)) {
    throw std::runtime_error(error);
  }
  for (const std::string& note : result.notes) std::printf("note: %s\n", note.c_str());
  const double log_s = result.LogSeconds();
  const double total_s = result.read_wall_s + result.replay_wall_s;
  std::printf(
      "replay %s: %.3f s of log (t = %.3f-%.3f s, %lld states, %lld inputs) replayed and "
      "compared in %.3f s: %.1fx real time (%.1fx with reading the log)\n",
      node.name.c_str(), log_s, 1e-6 * static_cast<double>(result.first_state_utime),
      1e-6 * static_cast<double>(result.last_state_utime),
      static_cast<long long>(result.states_fed), static_cast<long long>(result.inputs_fed),
      result.replay_wall_s, result.replay_wall_s > 0 ? log_s / result.replay_wall_s : 0.0,
      total_s > 0 ? log_s / total_s : 0.0);
  const int status = Report(result, a, "replay");
  if (!a.update) return status;
  if (!UpdateLog(a.files[0], node, result, &error)) throw std::runtime_error(error);
  std::printf("update %s: %s rewritten with the replayed outputs (", node.name.c_str(),
              a.files[0].c_str());
  bool first = true;
  for (const std::string& channel : node.outputs) {
    const ChannelReport& c = result.report.channels[channel];
    std::printf("%s%s: %zu written, %lld changed, %lld dropped", first ? "" : "; ", channel.c_str(),
                result.actual[channel].size(),
                static_cast<long long>(c.compared - c.identical + c.extra),
                static_cast<long long>(c.missing + c.repeats));
    first = false;
  }
  std::printf(")\n");
  return 0;
}

}  // namespace
}  // namespace quadsag::replay

int main(int argc, char** argv) {
  try {
    return quadsag::replay::Run(argc, argv);
  } catch (const quadsag::replay::UsageError& e) {
    if (e.what()[0] != '\0') std::fprintf(stderr, "quadsag_replay: %s\n", e.what());
    std::fputs(quadsag::replay::kUsage, e.what()[0] != '\0' ? stderr : stdout);
    return e.what()[0] != '\0' ? 2 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadsag_replay: %s\n", e.what());
    return 2;
  }
}
