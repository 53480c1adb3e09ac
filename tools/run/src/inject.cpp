#include "inject.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "quadsag/bus/malformed.hpp"
#include "quadsag/bus/sample_messages.hpp"
#include "run_support.hpp"

namespace quadsag::run {
namespace {

bool ParseNumber(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// Runs a program (no shell) and returns its exit status, -1 when it could not run.
int RunQuiet(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int null_fd = open("/dev/null", O_WRONLY);
    if (null_fd >= 0) {
      dup2(null_fd, STDOUT_FILENO);
      dup2(null_fd, STDERR_FILENO);
    }
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A bus channel's message type, as the sample message to forge and to garble.
struct ChannelType {
  const char* channel;
  // Encoded sample stamped `utime`; `small`: a small version (a 4x3 camera frame) for garbling,
  // whose malformed list grows with the square of the size.
  std::vector<uint8_t> (*encode)(int64_t utime, bool small);
};

template <class Msg>
std::vector<uint8_t> Stamped(Msg m, int64_t utime) {
  m.utime = utime;
  return hostile::Encode(m);
}

const std::vector<ChannelType>& ChannelTypes() {
  namespace s = bus::samples;
  static const std::vector<ChannelType> types = {
      {"ROBOT_STATE", [](int64_t t, bool) { return Stamped(s::RobotState(), t); }},
      {"LEG_COMMAND", [](int64_t t, bool) { return Stamped(s::LegCommand(), t); }},
      {"ARM_COMMAND", [](int64_t t, bool) { return Stamped(s::ArmCommand(), t); }},
      {"BASE_COMMAND", [](int64_t t, bool) { return Stamped(s::BaseCommand(), t); }},
      {"CAMERA",
       [](int64_t t, bool small) {
         return Stamped(small ? s::CameraFrame(4, 3) : s::CameraFrame(), t);
       }},
      {"DETECTIONS", [](int64_t t, bool) { return Stamped(s::Detections(), t); }},
      {"DETECTOR_TARGET", [](int64_t t, bool) { return Stamped(s::DetectorTarget(), t); }},
      {"GRASP_REQUEST", [](int64_t t, bool) { return Stamped(s::GraspRequest(), t); }},
      {"GRASP_CANDIDATES", [](int64_t t, bool) { return Stamped(s::GraspCandidates(), t); }},
      {"SAG_COMMAND", [](int64_t t, bool) { return Stamped(s::SagCommand(), t); }},
      {"ARM_STATUS", [](int64_t t, bool) { return Stamped(s::ArmStatus(), t); }},
      {"BT_STATUS", [](int64_t t, bool) { return Stamped(s::BtStatus(), t); }},
      {"HEARTBEAT", [](int64_t t, bool) { return Stamped(s::Heartbeat(), t); }},
      {"SIM_TRUTH", [](int64_t t, bool) { return Stamped(s::SimTruth(), t); }},
      {"SIM_CONTROL", [](int64_t t, bool) { return Stamped(s::SimControl(), t); }},
      {"ESTOP", [](int64_t t, bool) { return Stamped(s::Estop(), t); }},
  };
  return types;
}

const ChannelType* FindChannel(const std::string& channel) {
  for (const auto& c : ChannelTypes())
    if (channel == c.channel) return &c;
  return nullptr;
}

int64_t ToUs(double s) {
  return static_cast<int64_t>(std::llround(s * 1e6));
}

}  // namespace

std::vector<std::string> InjectableChannels() {
  std::vector<std::string> out;
  for (const auto& c : ChannelTypes()) out.emplace_back(c.channel);
  return out;
}

std::vector<uint8_t> ValidDatagram(const std::string& channel, int64_t utime) {
  const ChannelType* c = FindChannel(channel);
  return c ? c->encode(utime, false) : std::vector<uint8_t>{};
}

std::vector<std::vector<uint8_t>> MalformedDatagrams(const std::string& channel) {
  const ChannelType* c = FindChannel(channel);
  if (c == nullptr) return {};
  const auto other = ValidDatagram(channel == "ROBOT_STATE" ? "LEG_COMMAND" : "ROBOT_STATE", 0);
  std::vector<std::vector<uint8_t>> out;
  for (auto& d : hostile::Malformed(c->encode(0, true), other)) out.push_back(std::move(d.bytes));
  return out;
}

bool ParseInjection(const std::string& spec, const std::vector<std::string>& processes,
                    Injection* out, std::string* error) {
  const auto fail = [&](const std::string& why) {
    *error = "--inject '" + spec + "': " + why;
    return false;
  };
  const auto colon = spec.find(':');
  if (colon == std::string::npos)
    return fail(
        "expected kill:PROC@T, stop:PROC@T+D, loss:P, garbage:CHANNEL@HZ, forge:CHANNEL@HZ, "
        "clock:CHANNEL@T[,DT] or estop:T[+D]");
  const std::string kind = spec.substr(0, colon);
  const std::string rest = spec.substr(colon + 1);
  Injection inj;
  inj.spec = spec;
  if (kind == "loss") {
    inj.kind = Injection::Kind::kLoss;
    if (!ParseNumber(rest, &inj.percent) || inj.percent <= 0 || inj.percent > 100)
      return fail("the loss must be a percentage in (0, 100], got '" + rest + "'");
    *out = inj;
    return true;
  }
  if (kind == "estop") {
    inj.kind = Injection::Kind::kEstop;
    inj.channel = "ESTOP";
    std::string when = rest;
    if (const auto plus = when.find('+'); plus != std::string::npos) {
      if (!ParseNumber(when.substr(plus + 1), &inj.duration) || inj.duration <= 0 ||
          inj.duration > 1e6)
        return fail("the E-stop's duration must be a positive number of s of sim time, got '" +
                    when.substr(plus + 1) + "'");
      when = when.substr(0, plus);
    }
    if (!ParseNumber(when, &inj.t) || inj.t < 0 || inj.t > 1e6)
      return fail("expected estop:T[+D] (T, D in s of sim time), got '" + rest + "'");
    *out = inj;
    return true;
  }
  if (kind == "garbage" || kind == "forge" || kind == "clock") {
    inj.kind = kind == "garbage" ? Injection::Kind::kGarbage
               : kind == "forge" ? Injection::Kind::kForge
                                 : Injection::Kind::kClock;
    const auto at = rest.find('@');
    const std::string form =
        kind == "clock" ? "clock:CHANNEL@T[,DT] (T in s of sim time, DT in s, default 1000)"
                        : kind + ":CHANNEL@HZ (HZ datagrams per s of wall time)";
    if (at == std::string::npos) return fail("expected " + form);
    inj.channel = rest.substr(0, at);
    if (FindChannel(inj.channel) == nullptr) {
      std::string names;
      for (const auto& c : InjectableChannels()) names += (names.empty() ? "" : ", ") + c;
      return fail("no channel '" + inj.channel + "' (one of " + names + ")");
    }
    std::string value = rest.substr(at + 1);
    if (inj.kind == Injection::Kind::kClock) {
      const auto comma = value.find(',');
      if (comma != std::string::npos) {
        if (!ParseNumber(value.substr(comma + 1), &inj.offset_s) || inj.offset_s == 0 ||
            std::abs(inj.offset_s) > 1e9)
          return fail("the clock offset must be a nonzero number of s (at most 1e9), got '" +
                      value.substr(comma + 1) + "'");
        value = value.substr(0, comma);
      }
      if (!ParseNumber(value, &inj.t) || inj.t < 0 || inj.t > 1e6)
        return fail("the time must be a number of s of sim time >= 0, got '" + value + "'");
    } else if (!ParseNumber(value, &inj.rate_hz) || inj.rate_hz <= 0 || inj.rate_hz > 10000) {
      return fail("the rate must be in (0, 10000] datagrams per s, got '" + value + "'");
    }
    *out = inj;
    return true;
  }
  if (kind != "kill" && kind != "stop")
    return fail("unknown kind '" + kind + "' (kill, stop, loss, garbage, forge, clock or estop)");
  inj.kind = kind == "kill" ? Injection::Kind::kKill : Injection::Kind::kStop;
  const auto at = rest.find('@');
  if (at == std::string::npos)
    return fail(kind == "kill"
                    ? "expected kill:PROC@T (T in s of sim time)"
                    : "expected stop:PROC@T+D (T in s of sim time, D in s of wall time)");
  inj.process = rest.substr(0, at);
  bool known = false;
  std::string names;
  for (const auto& p : processes) {
    known |= p == inj.process;
    names += (names.empty() ? "" : ", ") + p;
  }
  if (!known) return fail("no process '" + inj.process + "' in the graph (" + names + ")");
  std::string when = rest.substr(at + 1);
  if (inj.kind == Injection::Kind::kStop) {
    const auto plus = when.find('+');
    if (plus == std::string::npos) return fail("expected stop:PROC@T+D (D: how long, s of wall)");
    if (!ParseNumber(when.substr(plus + 1), &inj.duration) || inj.duration <= 0 ||
        inj.duration > 600)
      return fail("the stop's duration must be in (0, 600] s, got '" + when.substr(plus + 1) + "'");
    when = when.substr(0, plus);
  }
  if (!ParseNumber(when, &inj.t) || inj.t < 0 || inj.t > 1e6)
    return fail("the time must be a number of s of sim time >= 0, got '" + when + "'");
  *out = inj;
  return true;
}

Injector::Injector(std::vector<Injection> injections, Publish publish)
    : injections_(std::move(injections)), publish_(std::move(publish)) {
  for (const auto& i : injections_) {
    InjectionResult r;
    r.spec = i.spec;
    results_.push_back(r);
    Stream st;
    if (i.kind == Injection::Kind::kGarbage) st.datagrams = MalformedDatagrams(i.channel);
    streams_.push_back(std::move(st));
  }
}

void Injector::PollBus(std::size_t k, double sim_t, double wall_now,
                       std::vector<std::string>* lines) {
  const Injection& inj = injections_[k];
  InjectionResult& r = results_[k];
  Stream& st = streams_[k];
  if (!publish_) {
    if (!r.fired) r.detail = "no bus to send on";
    return;
  }
  if (inj.kind == Injection::Kind::kEstop) {
    PollEstop(k, sim_t, wall_now, lines);
    return;
  }
  if (inj.kind == Injection::Kind::kClock) {
    if (r.fired || sim_t < inj.t) return;
    r.fired = true;
    r.sim_time = sim_t;
    publish_(inj.channel, ValidDatagram(inj.channel, ToUs(sim_t + inj.offset_s)));
    r.detail = "one " + inj.channel + " stamped " + (inj.offset_s > 0 ? "+" : "") +
               Fixed(inj.offset_s, 3) + " s from the sim time";
    lines->push_back(r.spec + ": " + r.detail + " at " + Fixed(sim_t, 3) + " s of sim time");
    return;
  }
  // garbage, forge: a steady rate in wall time from the first poll on (the sim is running).
  if (st.start_wall < 0) {
    st.start_wall = wall_now;
    r.fired = true;
    lines->push_back(r.spec + ": sending from " + Fixed(sim_t, 3) + " s of sim time");
  }
  const long due = static_cast<long>((wall_now - st.start_wall) * inj.rate_hz) + 1 - st.skipped;
  // At most a burst of 200 per poll: a runner that was away catches up without a flood.
  for (long n = 0; st.sent < due && n < 200; ++n) {
    if (inj.kind == Injection::Kind::kGarbage) {
      if (st.datagrams.empty()) break;
      publish_(inj.channel, st.datagrams[static_cast<std::size_t>(st.sent) % st.datagrams.size()]);
    } else {
      publish_(inj.channel, ValidDatagram(inj.channel, ToUs(sim_t)));
    }
    ++st.sent;
  }
  if (st.sent < due) st.skipped += due - st.sent;  // skipped, not owed
  r.detail = inj.kind == Injection::Kind::kGarbage
                 ? std::to_string(st.sent) + " malformed datagrams (" +
                       std::to_string(st.datagrams.size()) + " kinds) at " + Fixed(inj.rate_hz, 0) +
                       " Hz"
                 : std::to_string(st.sent) + " forged messages at " + Fixed(inj.rate_hz, 0) + " Hz";
}

void Injector::PollEstop(std::size_t k, double sim_t, double wall_now,
                         std::vector<std::string>* lines) {
  const Injection& inj = injections_[k];
  InjectionResult& r = results_[k];
  Stream& st = streams_[k];
  const auto send = [&](int8_t command) {
    estop_t m{};
    m.utime = ToUs(wall_now);
    m.command = command;
    m.source = "sag run --inject";
    m.reason = inj.spec;
    (operator_publish_ ? operator_publish_ : publish_)("ESTOP", hostile::Encode(m));
  };
  if (!r.fired) {
    if (sim_t < inj.t) return;
    r.fired = true;
    r.sim_time = sim_t;
    for (int i = 0; i < 3; ++i) send(estop_t::ENGAGE);  // datagrams get lost
    r.detail = "ENGAGE";
    lines->push_back(r.spec + ": ESTOP ENGAGE at " + Fixed(sim_t, 3) + " s of sim time");
    return;
  }
  if (inj.duration <= 0 || st.resets >= 5 || sim_t < r.sim_time + inj.duration) return;
  if (st.next_reset_wall >= 0 && wall_now < st.next_reset_wall) return;
  send(estop_t::RESET);
  st.next_reset_wall = wall_now + 0.2;
  if (st.resets++ == 0) {
    r.detail += ", RESET " + Fixed(sim_t - r.sim_time, 3) + " s later";
    lines->push_back(r.spec + ": ESTOP RESET at " + Fixed(sim_t, 3) + " s of sim time");
  }
}

bool Injector::SetUpLoss(std::string* error) {
  for (std::size_t k = 0; k < injections_.size(); ++k) {
    const Injection& inj = injections_[k];
    if (inj.kind != Injection::Kind::kLoss) continue;
    const std::string p = Fixed(inj.percent, 2) + "%";
    InjectionResult& r = results_[k];
    r.sim_time = 0;
    if (RunQuiet({"tc", "qdisc", "add", "dev", "lo", "root", "netem", "loss", p}) == 0) {
      r.fired = true;
      r.detail = "tc netem loss " + p + " on lo";
      continue;
    }
    // No sch_netem in this kernel: drop on input, per receiving socket, at random.
    const int mod = 10000;
    const int below = static_cast<int>(std::lround(inj.percent * 100.0));
    const bool ok = RunQuiet({"nft", "add", "table", "inet", "quadsag_loss"}) == 0 &&
                    RunQuiet({"nft", "add", "chain", "inet", "quadsag_loss", "in",
                              "{ type filter hook input priority 0; }"}) == 0 &&
                    RunQuiet({"nft", "add", "rule", "inet", "quadsag_loss", "in", "meta", "l4proto",
                              "udp", "numgen", "random", "mod", std::to_string(mod), "lt",
                              std::to_string(below), "drop"}) == 0;
    if (!ok) {
      r.detail = "neither tc netem nor nft works in this namespace";
      *error = "--inject " + inj.spec +
               ": cannot drop datagrams here (tc qdisc netem failed: no sch_netem in the "
               "kernel?; nft failed: is nftables installed?)";
      return false;
    }
    r.fired = true;
    r.detail = "nft input drop " + p + " of UDP datagrams (no sch_netem for tc netem)";
  }
  return true;
}

std::vector<std::string> Injector::Poll(double sim_t, const std::map<std::string, pid_t>& pids,
                                        double wall_now) {
  std::vector<std::string> lines;
  for (auto it = stopped_.begin(); it != stopped_.end();) {
    if (wall_now < it->resume_wall) {
      ++it;
      continue;
    }
    const bool ok = kill(-it->pid, SIGCONT) == 0;
    InjectionResult& r = results_[it->index];
    r.detail += ok ? "; SIGCONT after " + Fixed(wall_now - it->stop_wall, 2) + " s"
                   : "; SIGCONT: the process was gone (" + std::string(std::strerror(errno)) + ")";
    lines.push_back(r.spec + ": " + r.detail);
    it = stopped_.erase(it);
  }
  for (std::size_t k = 0; k < injections_.size(); ++k) {
    const Injection& inj = injections_[k];
    InjectionResult& r = results_[k];
    if (inj.kind == Injection::Kind::kGarbage || inj.kind == Injection::Kind::kForge ||
        inj.kind == Injection::Kind::kClock || inj.kind == Injection::Kind::kEstop) {
      PollBus(k, sim_t, wall_now, &lines);
      continue;
    }
    if (inj.kind == Injection::Kind::kLoss || r.fired || sim_t < inj.t) continue;
    const auto p = pids.find(inj.process);
    if (p == pids.end() || p->second <= 0) continue;  // not (yet, again) running: try later
    r.fired = true;
    r.sim_time = sim_t;
    r.pid = p->second;
    const int sig = inj.kind == Injection::Kind::kKill ? SIGKILL : SIGSTOP;
    if (kill(-p->second, sig) != 0) {
      r.detail =
          std::string(sig == SIGKILL ? "SIGKILL" : "SIGSTOP") + " failed: " + std::strerror(errno);
    } else {
      r.detail = sig == SIGKILL ? "SIGKILL" : "SIGSTOP";
      if (sig == SIGSTOP) stopped_.push_back({k, p->second, wall_now + inj.duration, wall_now});
    }
    lines.push_back(r.spec + ": " + r.detail + " to pid " + std::to_string(r.pid) + " at " +
                    Fixed(sim_t, 3) + " s of sim time");
  }
  return lines;
}

void Injector::ResumeAll() {
  for (const auto& s : stopped_) {
    kill(-s.pid, SIGCONT);
    results_[s.index].detail += "; SIGCONT at the end of the run";
  }
  stopped_.clear();
}

std::string DescribeDrops(const std::vector<Injection>& injections,
                          const ProcessCounters& counters) {
  std::vector<std::string> channels;
  for (const auto& inj : injections) {
    if (inj.channel.empty()) continue;
    bool seen = false;
    for (const auto& c : channels) seen |= c == inj.channel;
    if (!seen) channels.push_back(inj.channel);
  }
  std::string out;
  for (const auto& channel : channels) {
    std::string per;
    for (const auto& [process, by_name] : counters) {
      const auto& values = by_name;  // clang 14 cannot capture a structured binding
      const auto get = [&](const std::string& name) -> int64_t {
        const auto it = values.find(channel + "." + name);
        return it == values.end() ? -1 : it->second;
      };
      const int64_t decode = get("decode_errors"), rejected = get("rejected");
      if (decode < 0 && rejected < 0) continue;  // not a receiver of this channel
      per += (per.empty() ? "" : ", ") + process + " " +
             std::to_string(std::max<int64_t>(0, decode)) + " decode errors + " +
             std::to_string(std::max<int64_t>(0, rejected)) + " rejected";
      // On an authenticated bus the forgeries stop before decoding.
      const int64_t unauthenticated = get("unauthenticated"), replayed = get("replayed");
      if (unauthenticated > 0 || replayed > 0)
        per += " + " + std::to_string(std::max<int64_t>(0, unauthenticated)) +
               " unauthenticated + " + std::to_string(std::max<int64_t>(0, replayed)) + " replayed";
    }
    out +=
        (out.empty() ? "" : "; ") + channel + ": " + (per.empty() ? "no receiver reports it" : per);
  }
  return out;
}

std::string AddFaultFields(const std::string& json, const std::vector<InjectionResult>& injected,
                           const std::map<std::string, int>& restarts,
                           const std::map<std::string, int>& stalls, const std::string& drops) {
  // Flat string values: the batch reads run lines back as flat JSON objects.
  const auto close = json.rfind('}');
  if (close == std::string::npos) return json;
  std::string text;
  for (const auto& r : injected) {
    text += (text.empty() ? "" : "; ") + r.spec + " (" +
            (r.fired ? r.detail + (r.sim_time > 0 ? " at " + Fixed(r.sim_time, 3) + " s" : "")
                     : "not fired" + (r.detail.empty() ? "" : ": " + r.detail)) +
            ")";
  }
  const auto list = [](const std::map<std::string, int>& m, int* total) {
    std::string s;
    for (const auto& [k, v] : m) {
      s += (s.empty() ? "" : ",") + k + "=" + std::to_string(v);
      *total += v;
    }
    return s;
  };
  int restart_total = 0, stall_total = 0;
  const std::string r = list(restarts, &restart_total), st = list(stalls, &stall_total);
  const std::string add = ",\"injected\":\"" + JsonEscape(text) + "\",\"restarts\":\"" +
                          JsonEscape(r) + "\",\"restart_count\":" + std::to_string(restart_total) +
                          ",\"stalls\":\"" + JsonEscape(st) + "\"" +
                          (drops.empty() ? "" : ",\"drops\":\"" + JsonEscape(drops) + "\"");
  return json.substr(0, close) + add + json.substr(close);
}

}  // namespace quadsag::run
