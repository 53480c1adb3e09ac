#include "replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <lcm/lcm-cpp.hpp>
#include <unordered_map>

#include "log_io.hpp"
#include "quadsag/bus/channels.hpp"

namespace quadsag::replay {

namespace {

bool Contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

int64_t ToUtime(double seconds) {
  if (seconds <= -9e12) return std::numeric_limits<int64_t>::min();
  if (seconds >= 9e12) return std::numeric_limits<int64_t>::max();
  return static_cast<int64_t>(std::llround(seconds * 1e6));
}

std::string Join(const std::vector<std::string>& list) {
  std::string text;
  for (const std::string& s : list) text += (text.empty() ? "" : ", ") + s;
  return text;
}

// Captures what the node publishes on one channel.
struct Capture {
  std::string channel;
  ReplayResult* result = nullptr;
  const int64_t* current_event = nullptr;
  const int64_t* current_timestamp = nullptr;
  static void Handle(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/,
                     Capture* self) {
    OutputMessage m;
    const auto* data = static_cast<const uint8_t*>(rbuf->data);
    PeekUtime(data, rbuf->data_size, &m.utime);
    m.log_timestamp = *self->current_timestamp;
    m.after_event = *self->current_event;
    m.data.assign(data, data + rbuf->data_size);
    auto& list = self->result->actual[self->channel];
    list.push_back(std::move(m));
    self->result->produced.emplace_back(self->channel, list.size() - 1);
  }
};

}  // namespace

bool ReplayOptions::IsValid(std::string* error) const {
  if (std::isnan(from_s) || std::isnan(to_s) || from_s > to_s) {
    *error = "--from must not be after --to";
    return false;
  }
  return tolerances.IsValid(error);
}

bool ReadOutputs(const std::string& log_path, const NodeSpec& node, OutputsByChannel* outputs,
                 std::string* error) {
  return ForEachLogEvent(
      log_path,
      [&](int64_t timestamp, int64_t number, const std::string& channel, const uint8_t* data,
          int32_t size) {
        if (!Contains(node.outputs, channel)) return true;
        OutputMessage m;
        PeekUtime(data, static_cast<std::size_t>(size), &m.utime);
        m.log_timestamp = timestamp;
        m.after_event = number;
        m.data.assign(data, data + size);
        (*outputs)[channel].push_back(std::move(m));
        return true;
      },
      error);
}

bool ReadNodeEvents(const std::string& log_path, const NodeSpec& node,
                    std::vector<LogMessage>* events, int64_t* total_events, std::string* error) {
  events->clear();
  int64_t number = 0;
  const bool ok = ForEachLogEvent(
      log_path,
      [&](int64_t timestamp, int64_t, const std::string& channel, const uint8_t* data,
          int32_t size) {
        if (Contains(node.inputs, channel) || Contains(node.outputs, channel)) {
          events->push_back({timestamp, number, channel, std::vector<uint8_t>(data, data + size)});
        }
        ++number;
        return true;
      },
      error);
  if (total_events != nullptr) *total_events = number;
  return ok;
}

NodeStart FindNodeStart(const std::vector<LogMessage>& events, const NodeSpec& node) {
  NodeStart start;
  std::unordered_map<int64_t, int64_t> states;  // copies per utime, until the first answer
  bool found = false;
  for (const LogMessage& e : events) {
    int64_t utime = 0;
    if (!PeekUtime(e.data.data(), e.data.size(), &utime)) continue;
    if (e.channel == bus::channels::kRobotState) {
      if (!found) {
        ++states[utime];
      } else if (utime == start.utime) {
        ++start.copies;
      }
    } else if (e.channel == node.tick_output) {
      if (!found) {
        found = true;
        start.utime = utime;
        start.copies = states[utime];
      }
      if (utime == start.utime) ++start.answers;
    }
  }
  return start;
}

bool FindNodeStart(const std::string& log_path, const NodeSpec& node, NodeStart* start,
                   std::string* error) {
  std::vector<LogMessage> events;
  if (!ReadNodeEvents(log_path, node, &events, nullptr, error)) return false;
  *start = FindNodeStart(events, node);
  return true;
}

bool Replay(const std::string& log_path, const NodeSpec& node, const ReplayOptions& options,
            const lcmreflect::TypeRegistry& types, bool allow_no_outputs, ReplayResult* result,
            std::string* error) {
  if (!options.IsValid(error)) return false;
  *result = ReplayResult{};
  const auto read_start = std::chrono::steady_clock::now();
  std::vector<LogMessage> events;
  if (!ReadNodeEvents(log_path, node, &events, &result->events, error)) return false;
  result->read_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - read_start).count();
  // The logged outputs, and what the log holds of the node's inputs.
  std::map<std::string, int64_t> input_counts;
  for (const LogMessage& e : events) {
    if (Contains(node.inputs, e.channel)) ++input_counts[e.channel];
    if (!Contains(node.outputs, e.channel)) continue;
    OutputMessage m;
    PeekUtime(e.data.data(), e.data.size(), &m.utime);
    m.log_timestamp = e.timestamp;
    m.after_event = e.event_number;
    m.data = e.data;
    result->expected[e.channel].push_back(std::move(m));
  }
  if (input_counts[bus::channels::kRobotState] == 0) {
    *error = log_path + ": no ROBOT_STATE in the log: cannot replay " + node.name + " (it needs " +
             Join(node.inputs) + ")";
    return false;
  }
  for (const std::string& channel : node.inputs) {
    if (input_counts[channel] == 0) {
      result->notes.push_back("input " + channel + " is not in the log (the node sees none)");
    }
  }
  const auto ticks = result->expected.find(node.tick_output);
  if ((ticks == result->expected.end() || ticks->second.empty()) && !allow_no_outputs) {
    *error = log_path + ": no " + node.tick_output + " in the log: nothing to compare " +
             node.name + " with (record its outputs, or --update to write them)";
    return false;
  }
  // The node started with the first state it answered; earlier states came before it ran.
  const NodeStart node_start = FindNodeStart(events, node);
  const int64_t first_tick = node_start.utime;
  int64_t to_skip = node_start.skip();
  const int64_t to_utime = ToUtime(options.to_s);

  // The node on a private in-process bus.
  auto bus = bus::Bus::Open("memq://", error);
  if (!bus) return false;
  std::unique_ptr<NodeInstance> instance = CreateNode(node, *bus, options.settings, error);
  if (!instance) return false;
  int64_t current_event = -1, current_timestamp = 0;
  std::vector<std::unique_ptr<Capture>> captures;
  std::vector<lcm::Subscription*> subscriptions;
  for (const std::string& channel : node.outputs) {
    auto c = std::make_unique<Capture>();
    c->channel = channel;
    c->result = result;
    c->current_event = &current_event;
    c->current_timestamp = &current_timestamp;
    subscriptions.push_back(bus->lcm().subscribeFunction(channel, &Capture::Handle, c.get()));
    subscriptions.back()->setQueueCapacity(1 << 20);
    captures.push_back(std::move(c));
  }
  const auto start = std::chrono::steady_clock::now();
  bool started = false;
  for (const LogMessage& e : events) {
    if (!Contains(node.inputs, e.channel)) continue;
    if (e.channel == bus::channels::kRobotState) {
      int64_t utime = 0;
      if (PeekUtime(e.data.data(), e.data.size(), &utime)) {
        if (!started && utime < first_tick) continue;
        if (!started && utime == first_tick && to_skip > 0) {
          --to_skip;
          continue;
        }
        if (started && utime > to_utime) break;
        if (result->first_state_utime < 0) result->first_state_utime = utime;
        result->last_state_utime = utime;
      }
      started = true;
      ++result->states_fed;
    }
    current_event = e.event_number;
    current_timestamp = e.timestamp;
    ++result->inputs_fed;
    if (bus->lcm().publish(e.channel, e.data.data(), static_cast<unsigned>(e.data.size())) != 0 ||
        bus->HandleAvailable() < 0) {
      *error = "the in-process memq:// bus failed";
      return false;
    }
  }
  for (lcm::Subscription* s : subscriptions) bus->lcm().unsubscribe(s);

  ComparisonOptions compare;
  compare.from_utime = ToUtime(options.from_s);
  compare.to_utime = to_utime;
  compare.repeats_allowed = node.repeats_allowed;
  // Logged outputs after the last state fed cannot have been produced by it.
  if (result->last_state_utime >= 0) {
    compare.to_utime = std::min(compare.to_utime, result->last_state_utime);
  }
  // A run stopped right after a state can end the log before the node's answer to it: the
  // comparison ends at the last state the log holds an answer to.
  const auto answers = result->expected.find(node.tick_output);
  if (answers != result->expected.end() && !answers->second.empty()) {
    int64_t last_answered = answers->second.front().utime;
    for (const OutputMessage& m : answers->second) last_answered = std::max(last_answered, m.utime);
    if (last_answered < compare.to_utime && compare.to_utime == result->last_state_utime) {
      result->notes.push_back("the log ends before the " + node.tick_output +
                              " answering the last state (t = " +
                              std::to_string(1e-6 * static_cast<double>(compare.to_utime)) +
                              " s): compared up to the last answered state");
      compare.to_utime = last_answered;
    }
  }
  result->report =
      Compare(types, options.tolerances, node.outputs, result->expected, result->actual, compare);
  result->replay_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

bool UpdateLog(const std::string& log_path, const NodeSpec& node, const ReplayResult& result,
               std::string* error) {
  std::vector<LogMessage> messages;
  std::size_t next = 0;
  int64_t number = -1;
  auto emit_produced_after = [&](int64_t event) {
    for (; next < result.produced.size(); ++next) {
      const auto& [channel, index] = result.produced[next];
      const OutputMessage& m = result.actual.at(channel)[index];
      if (m.after_event > event) break;
      messages.push_back({m.log_timestamp, 0, channel, m.data});
    }
  };
  if (!ForEachLogEvent(
          log_path,
          [&](int64_t timestamp, int64_t, const std::string& channel, const uint8_t* data,
              int32_t size) {
            ++number;
            if (!Contains(node.outputs, channel)) {
              messages.push_back({timestamp, 0, channel, std::vector<uint8_t>(data, data + size)});
            }
            emit_produced_after(number);
            return true;
          },
          error)) {
    return false;
  }
  emit_produced_after(std::numeric_limits<int64_t>::max());
  return WriteLog(log_path, messages, error);
}

}  // namespace quadsag::replay
