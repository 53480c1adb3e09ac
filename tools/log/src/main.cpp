// quadsag_log: log tools. `export` turns the events of one channel of an lcm-logger log into CSV
// or JSON Lines, decoding them from the .lcm definitions (no generated code needed).
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "export_format.hpp"
#include "quadsag/lcmreflect/decoder.hpp"
#include "types_dir.hpp"

namespace quadsag::logtools {
namespace {

constexpr char kUsage[] =
    R"(usage: quadsag_log export LOG --channel NAME [--csv | --jsonl] [--out FILE]
                          [--types DIR] [--include-bytes] [--max-bytes N] [--strict]
       quadsag_log export LOG --list [--types DIR]

Decodes the events of one channel of an lcm-logger log from the .lcm type definitions and
writes one row per event (as `sag log export ...`).

  --channel NAME    the channel to export (exact name)
  --csv             CSV with a header line (default): log_utime, channel, then every field,
                    flattened ("detections[2].box[3]"); variable-length arrays give the union
                    of the columns of all events, cells of absent elements are empty
  --jsonl           one JSON object per line with the same names; NaN/inf are written as null
  --out FILE        write to FILE instead of standard output
  --types DIR       folder of .lcm files (default: share/quadsag/lcmtypes of the install, else
                    the source tree's lcmtypes/)
  --include-bytes   write every byte array as "<name>.hex" (default: only arrays up to
                    --max-bytes; every byte array always gets "<name>.length")
  --max-bytes N     largest byte array written as hex without --include-bytes (default 256)
  --strict          exit with status 3 when some events could not be decoded
  --list            print the channels of the log: messages, type, rate and size

log_utime is the logger's receive time (microseconds since the epoch); the message's own utime
field, if it has one, is a separate column. Events that cannot be decoded (unknown type,
truncated, bad array size) are skipped and counted on standard error.
Exit status: 0 done, 1 error (file, channel, types), 2 bad usage, 3 see --strict.
)";

struct Options {
  std::string log_path;
  std::string channel;
  bool jsonl = false;
  bool list = false;
  bool strict = false;
  std::string out_path;
  std::string types_dir;
  lcmreflect::DecodeOptions decode;
};

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

Options ParseArguments(int argc, char** argv) {
  Options options;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty()) throw UsageError("missing command");
  if (args[0] == "-h" || args[0] == "--help") throw UsageError("");
  if (args[0] != "export") throw UsageError("unknown command '" + args[0] + "'");
  bool csv = false;
  for (size_t i = 1; i < args.size(); ++i) {
    const std::string& arg = args[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw UsageError(arg + " needs a value");
      return args[++i];
    };
    if (arg == "-h" || arg == "--help") {
      throw UsageError("");
    } else if (arg == "--channel") {
      options.channel = value();
    } else if (arg == "--csv") {
      csv = true;
    } else if (arg == "--jsonl") {
      options.jsonl = true;
    } else if (arg == "--out") {
      options.out_path = value();
    } else if (arg == "--types") {
      options.types_dir = value();
    } else if (arg == "--include-bytes") {
      options.decode.include_all_bytes = true;
    } else if (arg == "--max-bytes") {
      const std::string text = value();
      char* end = nullptr;
      const long long n = std::strtoll(text.c_str(), &end, 10);
      if (text.empty() || *end != '\0' || n < 0) {
        throw UsageError("--max-bytes needs a byte count, got '" + text + "'");
      }
      options.decode.max_inline_bytes = n;
    } else if (arg == "--strict") {
      options.strict = true;
    } else if (arg == "--list") {
      options.list = true;
    } else if (!arg.empty() && arg[0] == '-') {
      throw UsageError("unknown option '" + arg + "'");
    } else if (options.log_path.empty()) {
      options.log_path = arg;
    } else {
      throw UsageError("unexpected argument '" + arg + "' (one log at a time)");
    }
  }
  if (options.log_path.empty()) throw UsageError("missing the LOG file");
  if (csv && options.jsonl) throw UsageError("--csv and --jsonl exclude each other");
  if (!options.list && options.channel.empty()) throw UsageError("missing --channel NAME");
  return options;
}

// lcm::LogFile opens anything; check first so that the error says what is wrong.
std::unique_ptr<lcm::LogFile> OpenLog(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::exists(path, error)) throw std::runtime_error(path + ": no such file");
  if (std::filesystem::is_directory(path, error)) {
    throw std::runtime_error(path + ": is a folder, not a log file");
  }
  auto log = std::make_unique<lcm::LogFile>(path, "r");
  if (!log->good()) {
    throw std::runtime_error(path + ": cannot open the log: " + std::strerror(errno));
  }
  return log;
}

std::string Hex(uint64_t value) {
  char text[24];
  std::snprintf(text, sizeof(text), "0x%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string TypeNameOf(const lcmreflect::TypeRegistry& registry, const void* data, size_t size) {
  uint64_t fingerprint = 0;
  if (!lcmreflect::PeekFingerprint(data, size, &fingerprint)) return "(too short)";
  const lcmreflect::StructDef* type = registry.FindByFingerprint(fingerprint);
  return type != nullptr ? type->full_name : "unknown " + Hex(fingerprint);
}

int ListChannels(const Options& options, const lcmreflect::TypeRegistry& registry) {
  struct ChannelSummary {
    int64_t messages = 0;
    int64_t bytes = 0;
    int64_t first_utime = 0;
    int64_t last_utime = 0;
    std::set<std::string> types;
  };
  std::map<std::string, ChannelSummary> channels;
  auto log = OpenLog(options.log_path);
  int64_t events = 0;
  while (const lcm::LogEvent* event = log->readNextEvent()) {
    ++events;
    ChannelSummary& summary = channels[event->channel];
    if (summary.messages == 0) summary.first_utime = event->timestamp;
    summary.last_utime = event->timestamp;
    ++summary.messages;
    summary.bytes += event->datalen;
    if (summary.types.size() < 4) {
      summary.types.insert(TypeNameOf(registry, event->data, static_cast<size_t>(event->datalen)));
    }
  }
  size_t width = 7;
  for (const auto& [name, summary] : channels) width = std::max(width, name.size());
  std::printf("%-*s %10s %10s %12s  %s\n", static_cast<int>(width), "CHANNEL", "MESSAGES",
              "RATE_HZ", "KB", "TYPE");
  for (const auto& [name, summary] : channels) {
    const double span_s = static_cast<double>(summary.last_utime - summary.first_utime) * 1e-6;
    const double rate = summary.messages > 1 && span_s > 0
                            ? static_cast<double>(summary.messages - 1) / span_s
                            : 0.0;
    std::string types;
    for (const std::string& type : summary.types) types += (types.empty() ? "" : ", ") + type;
    std::printf("%-*s %10lld %10.2f %12.1f  %s\n", static_cast<int>(width), name.c_str(),
                static_cast<long long>(summary.messages), rate,
                static_cast<double>(summary.bytes) / 1000.0, types.c_str());
  }
  std::printf("%lld events, %zu channels\n", static_cast<long long>(events), channels.size());
  return 0;
}

// Undecodable events, by reason, with the first example of each.
class DropCounter {
 public:
  void Add(int64_t event_number, const lcmreflect::DecodeError& error) {
    auto& [count, example] = by_reason_[lcmreflect::DecodeErrorReasonName(error.reason())];
    if (count++ == 0) example = "event " + std::to_string(event_number) + ": " + error.what();
    ++total_;
  }
  int64_t total() const { return total_; }
  void Report(const std::string& channel, int64_t events) const {
    if (total_ == 0) return;
    std::fprintf(stderr,
                 "quadsag_log: %lld of %lld events on '%s' could not be decoded and were "
                 "skipped:\n",
                 static_cast<long long>(total_), static_cast<long long>(events), channel.c_str());
    for (const auto& [reason, entry] : by_reason_) {
      std::fprintf(stderr, "  %lld %s (first: %s)\n", static_cast<long long>(entry.first),
                   reason.c_str(), entry.second.c_str());
    }
  }

 private:
  std::map<std::string, std::pair<int64_t, std::string>> by_reason_;
  int64_t total_ = 0;
};

// Visits the decoded events of the channel; returns the number of events on it.
template <typename Visitor>
int64_t ForEachMessage(const Options& options, const lcmreflect::TypeRegistry& registry,
                       DropCounter* drops, std::set<std::string>* other_channels, Visitor&& visit) {
  auto log = OpenLog(options.log_path);
  int64_t events = 0;
  while (const lcm::LogEvent* event = log->readNextEvent()) {
    if (event->channel != options.channel) {
      if (other_channels != nullptr) other_channels->insert(event->channel);
      continue;
    }
    ++events;
    try {
      const lcmreflect::DecodedMessage message = lcmreflect::Decode(
          registry, event->data, static_cast<size_t>(event->datalen), options.decode);
      std::vector<Cell> cells;
      cells.reserve(message.fields.size() + 2);
      cells.push_back({"log_utime", std::to_string(event->timestamp), Cell::Json::kNumber});
      cells.push_back({"channel", event->channel, Cell::Json::kString});
      for (Cell& cell : MessageCells(message)) cells.push_back(std::move(cell));
      visit(cells);
    } catch (const lcmreflect::DecodeError& error) {
      if (drops != nullptr) drops->Add(event->eventnum, error);
    }
  }
  return events;
}

class Output {
 public:
  explicit Output(const std::string& path) : path_(path.empty() ? "standard output" : path) {
    file_ = path.empty() ? stdout : std::fopen(path.c_str(), "w");
    if (file_ == nullptr) {
      throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    }
  }
  ~Output() {
    if (file_ != nullptr && file_ != stdout) std::fclose(file_);
  }
  void Write(const std::string& text) { std::fwrite(text.data(), 1, text.size(), file_); }
  void Close() {
    const bool failed = std::fflush(file_) != 0 || std::ferror(file_) != 0;
    if (file_ != stdout && std::fclose(file_) != 0) {
      file_ = nullptr;
      throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
    }
    file_ = nullptr;
    if (failed) throw std::runtime_error(path_ + ": write failed: " + std::strerror(errno));
  }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

int Export(const Options& options, const lcmreflect::TypeRegistry& registry) {
  DropCounter drops;
  std::set<std::string> other_channels;
  int64_t rows = 0;
  int64_t events = 0;
  std::optional<Output> out;
  if (options.jsonl) {
    out.emplace(options.out_path);
    events = ForEachMessage(options, registry, &drops, &other_channels,
                            [&](const std::vector<Cell>& cells) {
                              out->Write(JsonLine(cells));
                              ++rows;
                            });
  } else {
    // Two passes: the header must hold every column before the first row is written, and
    // keeping a whole log in memory is not an option for kHz channels.
    ColumnUnion columns;
    events = ForEachMessage(options, registry, &drops, &other_channels,
                            [&](const std::vector<Cell>& cells) { columns.Add(cells); });
    if (events > 0) {
      out.emplace(options.out_path);
      std::vector<std::string> names = columns.Columns();
      if (names.empty()) names = {"log_utime", "channel"};  // no event decoded: header only
      CsvRowWriter writer(std::move(names));
      out->Write(writer.Header());
      ForEachMessage(options, registry, nullptr, nullptr, [&](const std::vector<Cell>& cells) {
        out->Write(writer.Row(cells));
        ++rows;
      });
    }
  }
  if (events == 0) {
    std::string names;
    for (const std::string& name : other_channels) names += (names.empty() ? "" : ", ") + name;
    throw std::runtime_error(
        "channel '" + options.channel + "' is not in " + options.log_path +
        (names.empty() ? " (the log is empty)" : " (channels: " + names + ")"));
  }
  out->Close();
  drops.Report(options.channel, events);
  std::fprintf(stderr, "quadsag_log: wrote %lld rows from '%s'%s%s\n", static_cast<long long>(rows),
               options.channel.c_str(), options.out_path.empty() ? "" : " to ",
               options.out_path.c_str());
  return options.strict && drops.total() > 0 ? 3 : 0;
}

}  // namespace
}  // namespace quadsag::logtools

int main(int argc, char** argv) {
  using namespace quadsag::logtools;
  Options options;
  try {
    options = ParseArguments(argc, argv);
  } catch (const UsageError& error) {
    const bool help = error.what()[0] == '\0';
    if (!help) std::fprintf(stderr, "quadsag_log: %s\n\n", error.what());
    std::fputs(kUsage, help ? stdout : stderr);
    return help ? 0 : 2;
  }
  try {
    const quadsag::lcmreflect::TypeRegistry registry = LoadTypes(options.types_dir, nullptr);
    return options.list ? ListChannels(options, registry) : Export(options, registry);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "quadsag_log: %s\n", error.what());
    return 1;
  }
}
