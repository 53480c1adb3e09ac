#include "compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unordered_map>

#include "quadsag/bus/auth.hpp"
#include "quadsag/config/yaml_reader.hpp"
#include "quadsag/lcmreflect/decoder.hpp"

namespace quadsag::replay {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double FieldError(const lcmreflect::Field& a, const lcmreflect::Field& b) {
  using lcmreflect::FieldKind;
  if (a.kind != b.kind) return kInf;
  switch (a.kind) {
    case FieldKind::kInteger:
    case FieldKind::kBoolean:
      return std::fabs(static_cast<double>(a.integer) - static_cast<double>(b.integer));
    case FieldKind::kFloat:
    case FieldKind::kDouble: {
      if (std::isnan(a.real) || std::isnan(b.real)) {
        return std::isnan(a.real) && std::isnan(b.real) ? 0.0 : kInf;
      }
      if (a.real == b.real) return 0.0;  // also equal infinities
      return std::fabs(a.real - b.real);
    }
    case FieldKind::kString:
    case FieldKind::kBytes:
      return a.integer == b.integer && a.text == b.text ? 0.0 : kInf;
  }
  return kInf;
}

bool IsText(const lcmreflect::Field& f) {
  return f.kind == lcmreflect::FieldKind::kString || f.kind == lcmreflect::FieldKind::kBytes;
}

class ChannelComparer {
 public:
  ChannelComparer(const lcmreflect::TypeRegistry& types, const Tolerances& tolerances,
                  std::string channel, ChannelReport* report)
      : types_(types), tolerances_(tolerances), channel_(std::move(channel)), report_(report) {
    decode_.include_all_bytes = true;
  }

  void Pair(const OutputMessage& expected, const OutputMessage& actual) {
    ++report_->compared;
    // The LCM messages, not their datagram trailers (sender, sequence, MAC: transport, different
    // in every run, and absent from logs recorded before them).
    const std::size_t ne =
        bus::ParseTrailer(expected.data.data(), expected.data.size()).payload_size;
    const std::size_t na = bus::ParseTrailer(actual.data.data(), actual.data.size()).payload_size;
    if (ne == na && std::equal(expected.data.begin(), expected.data.begin() + static_cast<long>(ne),
                               actual.data.begin())) {
      ++report_->identical;
      // Decode a message of a size not seen yet, so that the table lists its fields.
      if (sizes_seen_.insert(expected.data.size()).second) {
        Fields(expected, &scratch_expected_);
        for (const lcmreflect::Field& f : scratch_expected_) Stats(f.name, IsText(f));
      }
      return;
    }
    sizes_seen_.insert(expected.data.size());
    if (!Fields(expected, &scratch_expected_) || !Fields(actual, &scratch_actual_)) return;
    std::unordered_map<std::string, const lcmreflect::Field*> by_name;
    for (const lcmreflect::Field& f : scratch_expected_) by_name.emplace(f.name, &f);
    bool diverged = false;
    for (const lcmreflect::Field& f : scratch_actual_) {
      auto it = by_name.find(f.name);
      const double error = it == by_name.end() ? kInf : FieldError(*it->second, f);
      if (it != by_name.end()) by_name.erase(it);
      diverged |= Record(f.name, IsText(f), error, actual.utime);
    }
    for (const auto& [name, f] : by_name) {  // in the log only
      diverged |= Record(name, IsText(*f), kInf, actual.utime);
    }
    (void)diverged;
  }

 private:
  bool Fields(const OutputMessage& m, std::vector<lcmreflect::Field>* out) {
    try {
      *out = lcmreflect::Decode(types_, m.data.data(), m.data.size(), decode_).fields;
      return true;
    } catch (const lcmreflect::DecodeError& e) {
      if (report_->undecodable++ == 0) {
        report_->decode_error = "t = " + std::to_string(m.utime * 1e-6) + " s: " + e.what();
      }
      return false;
    }
  }

  FieldStats& Stats(const std::string& name, bool text) {
    auto [it, inserted] = report_->fields.try_emplace(name);
    if (inserted) {
      report_->field_order.push_back(name);
      it->second.tolerance = tolerances_.For(channel_, name);
      it->second.text = text;
    }
    return it->second;
  }

  bool Record(const std::string& name, bool text, double error, int64_t utime) {
    FieldStats& s = Stats(name, text);
    s.sum_squared += error * error;
    if (error > s.max_error) {
      s.max_error = error;
      s.max_error_utime = utime;
    }
    if (!(error <= s.tolerance)) {
      ++s.divergent_messages;
      if (s.first_divergence_utime < 0 || utime < s.first_divergence_utime) {
        s.first_divergence_utime = utime;
      }
      return true;
    }
    return false;
  }

  const lcmreflect::TypeRegistry& types_;
  const Tolerances& tolerances_;
  std::string channel_;
  ChannelReport* report_;
  lcmreflect::DecodeOptions decode_;
  std::set<std::size_t> sizes_seen_;
  std::vector<lcmreflect::Field> scratch_expected_, scratch_actual_;
};

std::string Seconds(int64_t utime) {
  if (utime < 0) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", static_cast<double>(utime) * 1e-6);
  return text;
}

std::string Number(double v, bool text) {
  if (text) return v == 0 ? "same" : "differs";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.3g", v);
  return buffer;
}

}  // namespace

bool GlobMatch(const std::string& pattern, const std::string& text) {
  // Iterative matcher with one backtrack point: linear for '*'-only patterns.
  std::size_t p = 0, t = 0, star = std::string::npos, mark = 0;
  while (t < text.size()) {
    if (p < pattern.size() && pattern[p] == '*') {
      star = p++;
      mark = t;
    } else if (p < pattern.size() && pattern[p] == text[t]) {
      ++p;
      ++t;
    } else if (star != std::string::npos) {
      p = star + 1;
      t = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

bool Tolerances::IsValid(std::string* error) const {
  if (!std::isfinite(default_tolerance) || default_tolerance < 0) {
    *error = "default: a tolerance must be a finite number >= 0";
    return false;
  }
  for (const auto& [pattern, value] : fields) {
    if (pattern.find('.') == std::string::npos || pattern.front() == '.') {
      *error = "fields: '" + pattern + "' is not CHANNEL.field (e.g. ARM_COMMAND.tau_ff[*])";
      return false;
    }
    if (!std::isfinite(value) || value < 0) {
      *error = "fields." + pattern + ": a tolerance must be a finite number >= 0";
      return false;
    }
  }
  return true;
}

double Tolerances::For(const std::string& channel, const std::string& field) const {
  const std::string name = channel + "." + field;
  double best = default_tolerance;
  std::size_t best_length = 0;
  for (const auto& [pattern, value] : fields) {
    if (pattern.size() >= best_length && GlobMatch(pattern, name)) {
      best = value;
      best_length = pattern.size();
    }
  }
  return best;
}

bool LoadTolerances(const std::string& path, Tolerances* tolerances, std::string* error) {
  return config::LoadYamlFile(path, tolerances, error);
}

bool ChannelReport::Diverged() const {
  if (missing > 0 || extra > 0 || undecodable > 0) return true;
  for (const auto& [name, s] : fields) {
    if (s.first_divergence_utime >= 0) return true;
  }
  return false;
}

bool ComparisonReport::Diverged() const {
  for (const auto& [name, c] : channels) {
    if (c.Diverged()) return true;
  }
  return false;
}

std::string ComparisonReport::FirstDivergence() const {
  int64_t first = -1;
  std::string what;
  auto consider = [&](int64_t utime, const std::string& text) {
    if (utime >= 0 && (first < 0 || utime < first)) {
      first = utime;
      what = text + " at t = " + Seconds(utime) + " s";
    }
  };
  for (const auto& [channel, c] : channels) {
    for (const std::string& name : c.field_order) {
      const FieldStats& s = c.fields.at(name);
      if (s.first_divergence_utime < 0) continue;
      consider(s.first_divergence_utime, channel + "." + name + " (max error " +
                                             Number(s.max_error, s.text) + ", tolerance " +
                                             Number(s.tolerance, false) + ")");
    }
    consider(c.first_missing_utime, channel + ": a logged message the replay did not produce");
    consider(c.first_extra_utime, channel + ": a message the log does not have");
  }
  return what;
}

ComparisonReport Compare(const lcmreflect::TypeRegistry& types, const Tolerances& tolerances,
                         const std::vector<std::string>& channels, const OutputsByChannel& expected,
                         const OutputsByChannel& actual, const ComparisonOptions& options) {
  static const std::vector<OutputMessage> kNone;
  ComparisonReport report;
  auto in_window = [&](const OutputMessage& m) {
    return m.utime >= options.from_utime && m.utime <= options.to_utime;
  };
  for (const std::string& channel : channels) {
    ChannelReport& c = report.channels[channel];
    const auto e_it = expected.find(channel);
    const auto a_it = actual.find(channel);
    const std::vector<OutputMessage>& want = e_it != expected.end() ? e_it->second : kNone;
    const std::vector<OutputMessage>& got = a_it != actual.end() ? a_it->second : kNone;
    std::unordered_map<int64_t, std::vector<std::size_t>> by_utime;
    for (std::size_t i = 0; i < want.size(); ++i) {
      if (in_window(want[i])) by_utime[want[i].utime].push_back(i);
    }
    std::vector<char> used(want.size(), 0);
    std::unordered_map<int64_t, std::size_t> next;  // per utime, the next candidate
    ChannelComparer comparer(types, tolerances, channel, &c);
    const bool repeats_ok = options.repeats_allowed.count(channel) > 0;
    for (const OutputMessage& m : got) {
      if (!in_window(m)) continue;
      auto it = by_utime.find(m.utime);
      std::size_t& k = next[m.utime];
      if (repeats_ok && it != by_utime.end() && k > 0 && k >= it->second.size()) {
        ++c.repeats;  // e.g. a live process' wall-clock hold after the log ended
        continue;
      }
      if (it == by_utime.end() || k >= it->second.size()) {
        ++c.extra;
        if (c.first_extra_utime < 0) c.first_extra_utime = m.utime;
        continue;
      }
      const std::size_t index = it->second[k++];
      used[index] = 1;
      comparer.Pair(want[index], m);
    }
    for (const auto& [utime, indices] : by_utime) {
      const std::size_t matched = next.count(utime) > 0 ? next[utime] : 0;
      for (std::size_t k = std::min(matched, indices.size()); k < indices.size(); ++k) {
        if (repeats_ok && matched > 0) {
          ++c.repeats;
        } else {
          ++c.missing;
          if (c.first_missing_utime < 0 || utime < c.first_missing_utime) {
            c.first_missing_utime = utime;
          }
        }
      }
    }
  }
  return report;
}

std::string FormatReport(const ComparisonReport& report, bool only_diverged) {
  std::string out;
  char line[512];
  for (const auto& [channel, c] : report.channels) {
    std::snprintf(line, sizeof(line),
                  "%s: %lld compared (%lld byte-identical), %lld missing%s%s, %lld extra%s%s",
                  channel.c_str(), static_cast<long long>(c.compared),
                  static_cast<long long>(c.identical), static_cast<long long>(c.missing),
                  c.missing > 0 ? " from t = " : "",
                  c.missing > 0 ? Seconds(c.first_missing_utime).c_str() : "",
                  static_cast<long long>(c.extra), c.extra > 0 ? " from t = " : "",
                  c.extra > 0 ? Seconds(c.first_extra_utime).c_str() : "");
    out += line;
    if (c.repeats > 0) {
      out += ", " + std::to_string(c.repeats) +
             " repeats of an answered utime not compared (wall-clock holds)";
    }
    if (c.undecodable > 0) {
      out += ", " + std::to_string(c.undecodable) + " undecodable (" + c.decode_error + ")";
    }
    out += c.Diverged() ? "  DIVERGED\n" : "\n";
    std::snprintf(line, sizeof(line), "  %-32s %10s %10s %10s %12s\n", "field", "max_err",
                  "rms_err", "tolerance", "first_div_s");
    bool header = false;
    for (const std::string& name : c.field_order) {
      const FieldStats& s = c.fields.at(name);
      const bool diverged = s.first_divergence_utime >= 0;
      if (only_diverged && !diverged) continue;
      if (!header) {
        out += line;
        header = true;
      }
      const double rms = c.compared > 0 ? std::sqrt(s.sum_squared / c.compared) : 0.0;
      char row[512];
      std::snprintf(row, sizeof(row), "  %-32s %10s %10s %10s %12s%s\n", name.c_str(),
                    Number(s.max_error, s.text).c_str(), Number(rms, s.text).c_str(),
                    Number(s.tolerance, false).c_str(), Seconds(s.first_divergence_utime).c_str(),
                    diverged ? "  <-" : "");
      out += row;
    }
  }
  return out;
}

}  // namespace quadsag::replay
