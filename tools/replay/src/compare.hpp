// Field-by-field comparison of a node's outputs (replayed) with the outputs in a log
// (expected), decoded generically from the .lcm definitions so that every field is compared.
// Messages are matched per channel by their utime (the state they answer) and, for equal utimes,
// by order.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "quadsag/lcmreflect/type_registry.hpp"

namespace quadsag::replay {

// Absolute tolerances: `default` for every field, `fields` overrides per "CHANNEL.field" pattern
// ('*' matches any run of characters; the longest matching pattern wins).
struct Tolerances {
  double default_tolerance = 1e-9;
  std::map<std::string, double> fields;

  template <class A>
  void Serialize(A* a) {
    a->VisitOptional("default", &default_tolerance);
    a->VisitOptional("fields", &fields);
  }
  bool IsValid(std::string* error) const;
  double For(const std::string& channel, const std::string& field) const;
};

bool LoadTolerances(const std::string& path, Tolerances* tolerances, std::string* error);
// True when `text` matches the glob `pattern` ('*' only).
bool GlobMatch(const std::string& pattern, const std::string& text);

// One encoded output message.
struct OutputMessage {
  int64_t utime = 0;
  int64_t log_timestamp = 0;
  int64_t after_event = -1;  // index of the log event it was logged at / produced after
  std::vector<uint8_t> data;
};
using OutputsByChannel = std::map<std::string, std::vector<OutputMessage>>;

struct FieldStats {
  double max_error = 0;
  double sum_squared = 0;
  double tolerance = 0;
  int64_t first_divergence_utime = -1;  // robot time of the first error beyond tolerance
  int64_t max_error_utime = -1;
  int64_t divergent_messages = 0;
  bool text = false;  // a string or byte field: errors are 0 (same) or inf (differs)
};

struct ChannelReport {
  int64_t compared = 0;
  int64_t identical = 0;  // byte-identical messages
  int64_t missing = 0;    // in the log, not produced by the replay
  int64_t extra = 0;      // produced by the replay, not in the log
  int64_t repeats = 0;    // logged again with an already-seen utime (wall-clock holds)
  int64_t first_missing_utime = -1;
  int64_t first_extra_utime = -1;
  int64_t undecodable = 0;
  std::string decode_error;
  std::map<std::string, FieldStats> fields;  // by flattened field name
  std::vector<std::string> field_order;      // as the message lays them out
  bool Diverged() const;
};

struct ComparisonOptions {
  int64_t from_utime = std::numeric_limits<int64_t>::min();
  int64_t to_utime = std::numeric_limits<int64_t>::max();
  // Channels on which a second logged message with an already-matched utime is expected and not
  // replayable (the arm controller's wall-clock stale-state holds).
  std::set<std::string> repeats_allowed;
};

struct ComparisonReport {
  std::map<std::string, ChannelReport> channels;
  bool Diverged() const;
  // The earliest divergence over all channels and fields ("" when none).
  std::string FirstDivergence() const;
};

// Compares `actual` with `expected` on every channel of `channels`.
ComparisonReport Compare(const lcmreflect::TypeRegistry& types, const Tolerances& tolerances,
                         const std::vector<std::string>& channels, const OutputsByChannel& expected,
                         const OutputsByChannel& actual, const ComparisonOptions& options);

// The table: per channel the message counts, per field max and RMS error, tolerance and the
// time of the first divergence. `only_diverged` leaves out the fields within tolerance.
std::string FormatReport(const ComparisonReport& report, bool only_diverged);

}  // namespace quadsag::replay
