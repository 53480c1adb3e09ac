#include "quadsag/launcher/launcher.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <limits.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <lcm/lcm-cpp.hpp>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/wire.hpp"
#include "quadsag/heartbeat_t.hpp"
#include "quadsag/launcher/backoff.hpp"

extern char** environ;

namespace quadsag::launcher {
namespace {

// The bus library owns the default URL (loopback only, receive buffer sized for camera frames).
constexpr const char* kDefaultUrl = bus::kDefaultLcmUrl;
constexpr std::size_t kMaxLineBytes = 64 * 1024;  // longer lines are split, never buffered
constexpr double kLoggerStopTimeoutS = 5.0;
// Messages the last processes sent just before exiting are still in flight to the recorder.
constexpr double kLoggerSettleS = 0.3;
constexpr double kReapTimeoutS = 5.0;  // after SIGKILL, how long to wait for the kernel

double NowS() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string DescribeStatus(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "status " + std::to_string(status);
}

std::string FindInPath(const std::string& program, const std::string& path) {
  if (program.find('/') != std::string::npos)
    return access(program.c_str(), X_OK) == 0 ? program : "";
  std::size_t begin = 0;
  while (begin <= path.size()) {
    std::size_t end = path.find(':', begin);
    if (end == std::string::npos) end = path.size();
    const std::string dir = end > begin ? path.substr(begin, end - begin) : ".";
    const std::string candidate = dir + "/" + program;
    struct stat st {};
    if (stat(candidate.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
        access(candidate.c_str(), X_OK) == 0)
      return candidate;
    begin = end + 1;
  }
  return "";
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g s", s);
  return text;
}

void WriteAll(int fd, const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // a closed terminal must not stop the launcher
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

enum class State {
  kWaiting,   // dependencies not ready yet
  kStarting,  // running (or, remote, expected), not ready yet
  kReady,     // ready
  kBackoff,   // ended, restart scheduled
  kDone,      // ended for good, not an error
  kFailed,    // ended for good, an error
};

struct Proc {
  ProcessSpec spec;
  bool local = true;
  bool is_logger = false;
  State state = State::kWaiting;
  bool ever_ready = false;
  pid_t pid = -1;  // also the process group id
  double start_time = 0;
  double wait_since = 0;  // readiness deadline base
  double restart_at = 0;
  double sigint_time = -1;  // -1: not asked to stop in this incarnation
  bool sigkilled = false;
  double last_heartbeat = 0;     // wall (monotonic) time of this incarnation's last heartbeat
  bool watchdog_killed = false;  // this incarnation was killed for a stale heartbeat
  int starts = 0;
  int log_fd = -1;
  std::string color;
  std::unique_ptr<RestartSchedule> schedule;
};

struct Stream {
  int fd = -1;
  int proc = -1;
  std::string partial;
};

class Runner {
 public:
  Runner(const Graph& graph, const LaunchOptions& options)
      : graph_(graph), options_(options), lcm_(options.lcm_url) {}
  ~Runner();

  int Run();

 private:
  bool Setup();
  void Log(const std::string& text);
  void Event(const std::string& what, const Proc& p, const std::string& detail = "");
  bool Start(int i);
  void MarkReady(int i, const std::string& via);
  void OnExit(int i, int status);
  void Reap();
  void ReadStream(Stream* s);
  void EmitLine(int proc, const std::string& line);
  void Step(double now);
  void BeginShutdown(const std::string& reason);
  void StopStep(double now);
  bool AnyRunning(bool include_logger) const;
  void KillStrays();
  double NextDeadline(double now) const;
  // Through the C API: LCM 1.3.1's C++ member-handler template trips UBSan.
  static void OnHeartbeatData(const lcm_recv_buf_t* rbuf, const char* channel, void* self);
  void OnHeartbeat(const heartbeat_t& msg);
  std::vector<std::string> ChildEnv(const Proc& p) const;

  const Graph& graph_;
  LaunchOptions options_;
  lcm::LCM lcm_;
  std::optional<bus::RawGate> heartbeat_gate_;  // checks trailers (and MACs when keyed)
  std::vector<Proc> procs_;  // the graph's, in file order, then the logger if recording
  std::vector<int> order_;   // start order (indices into procs_)
  std::map<std::string, int> index_;
  std::vector<Stream> streams_;
  int signal_fd_ = -1;
  int events_fd_ = -1;
  int logger_ = -1;
  std::size_t name_width_ = 0;
  double start_time_ = 0;
  bool shutting_down_ = false;
  int stop_signals_ = 0;  // SIGINT/SIGTERM/SIGHUP received
  bool failed_ = false;
  double last_exit_time_ = 0;  // of a graph process
  std::string child_path_;
};

Runner::~Runner() {
  for (auto& s : streams_)
    if (s.fd >= 0) close(s.fd);
  for (auto& p : procs_)
    if (p.log_fd >= 0) close(p.log_fd);
  if (events_fd_ >= 0) close(events_fd_);
  if (signal_fd_ >= 0) close(signal_fd_);
}

void Runner::Log(const std::string& text) {
  WriteAll(STDERR_FILENO, "[launch] " + text + "\n");
}

void Runner::Event(const std::string& what, const Proc& p, const std::string& detail) {
  if (events_fd_ < 0) return;
  char stamp[32];
  std::snprintf(stamp, sizeof(stamp), "%.6f", NowS());
  WriteAll(events_fd_, std::string(stamp) + " " + what + " " + p.spec.name +
                           (detail.empty() ? "" : " " + detail) + "\n");
}

std::vector<std::string> Runner::ChildEnv(const Proc& p) const {
  std::map<std::string, std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  env["PATH"] = child_path_;
  env["LCM_DEFAULT_URL"] = options_.lcm_url;
  env["QUADSAG_PROCESS_NAME"] = p.spec.name;
  env["QUADSAG_RUN_DIR"] = options_.run_dir;
  if (options_.bus_key_file.empty())
    env.erase(bus::kBusKeyFileEnv);
  else
    env[bus::kBusKeyFileEnv] = options_.bus_key_file;
  for (const auto& [k, v] : p.spec.env) env[k] = v;
  std::vector<std::string> out;
  for (const auto& [k, v] : env) out.push_back(k + "=" + v);
  return out;
}

bool Runner::Setup() {
  start_time_ = NowS();
  if (mkdir(options_.run_dir.c_str(), 0755) != 0 && errno != EEXIST) {
    Log("cannot create run directory " + options_.run_dir + ": " + std::strerror(errno));
    return false;
  }
  events_fd_ = open((options_.run_dir + "/events.log").c_str(),
                    O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (events_fd_ < 0) {
    Log("cannot write " + options_.run_dir + "/events.log: " + std::strerror(errno));
    return false;
  }
  if (!lcm_.good()) {
    Log("cannot open the LCM bus at '" + options_.lcm_url + "'");
    return false;
  }
  std::optional<bus::BusKey> key;
  if (!options_.bus_key_file.empty()) {
    bus::BusKey k{};
    std::string why;
    if (!bus::LoadBusKey(options_.bus_key_file, &k, &why)) {
      Log("authenticated bus: " + why);
      return false;
    }
    key = k;
    Log("authenticated bus: every process signs with " + options_.bus_key_file);
  }
  heartbeat_gate_.emplace(key);
  lcm_subscribe(lcm_.getUnderlyingLCM(), "HEARTBEAT", &Runner::OnHeartbeatData, this);

  const char* path = std::getenv("PATH");
  child_path_ = options_.self_dir + (path && *path ? std::string(":") + path : "");

  static const char* kColors[] = {"\033[36m", "\033[33m", "\033[32m", "\033[35m",
                                  "\033[34m", "\033[91m", "\033[96m", "\033[93m"};
  for (const auto& spec : graph_.processes) {
    Proc p;
    p.spec = spec;
    p.local = Graph::IsLocal(spec, options_.host);
    p.schedule = std::make_unique<RestartSchedule>(spec.restart);
    procs_.push_back(std::move(p));
  }
  index_ = IndexByName(graph_);
  order_ = StartOrder(graph_);
  if (options_.record) {
    Proc p;
    p.spec.name = "lcm-logger";
    // The run folder is this run's: an earlier run's bus.lcmlog in it is replaced, as the process
    // logs are (lcm-logger without --force exits and the run is silently not recorded).
    p.spec.command = {"lcm-logger", "--quiet", "--force", "--lcm-url=" + options_.lcm_url,
                      options_.run_dir + "/bus.lcmlog"};
    p.is_logger = true;
    p.schedule = std::make_unique<RestartSchedule>(RestartPolicy{});
    logger_ = static_cast<int>(procs_.size());
    procs_.push_back(std::move(p));
  }
  for (std::size_t i = 0; i < procs_.size(); ++i) {
    Proc& p = procs_[i];
    name_width_ = std::max(name_width_, p.spec.name.size());
    if (options_.color) p.color = kColors[i % (sizeof(kColors) / sizeof(kColors[0]))];
    if (!p.local) continue;
    const std::string log = options_.run_dir + "/" + p.spec.name + ".log";
    p.log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
    if (p.log_fd < 0) {
      Log("cannot write " + log + ": " + std::strerror(errno));
      return false;
    }
  }

  // Signals arrive through a descriptor so the loop sees them between steps, never mid-write.
  sigset_t mask;
  sigemptyset(&mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGCHLD}) sigaddset(&mask, sig);
  if (sigprocmask(SIG_BLOCK, &mask, nullptr) != 0 ||
      (signal_fd_ = signalfd(-1, &mask, SFD_CLOEXEC | SFD_NONBLOCK)) < 0) {
    Log(std::string("cannot set up signal handling: ") + std::strerror(errno));
    return false;
  }
  signal(SIGPIPE, SIG_IGN);
  // Orphaned grandchildren come back to us instead of init, so none outlives the launcher.
  prctl(PR_SET_CHILD_SUBREAPER, 1);
  return true;
}

bool Runner::Start(int i) {
  Proc& p = procs_[i];
  const double now = NowS();
  if (!p.local) {  // another host runs it; we only watch for its heartbeat
    p.state = State::kStarting;
    p.wait_since = now;
    Event("wait", p, "host=" + p.spec.host);
    Log("waiting for '" + p.spec.name + "' on host '" + p.spec.host + "'");
    if (p.spec.ready == "started") MarkReady(i, "assumed");
    return true;
  }
  const std::string program = FindInPath(p.spec.command[0], child_path_);
  if (program.empty()) {
    Log("'" + p.spec.name + "': cannot find program '" + p.spec.command[0] +
        "' (PATH=" + child_path_ + ")");
    Event("failed", p, "reason=not-found");
    p.state = State::kFailed;
    if (p.spec.required || p.is_logger) {
      failed_ = true;
      BeginShutdown("'" + p.spec.name + "' cannot start");
    }
    return false;
  }
  int out[2], err[2], exec_report[2];
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0 ||
      pipe2(exec_report, O_CLOEXEC) != 0) {
    Log(std::string("pipe: ") + std::strerror(errno));
    failed_ = true;
    BeginShutdown("out of file descriptors");
    return false;
  }
  const std::vector<std::string> env = ChildEnv(p);
  std::vector<char*> argv, envp;
  for (const auto& a : p.spec.command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const pid_t parent = getpid();

  const pid_t pid = fork();
  if (pid == 0) {
    // Child: own process group (so the whole group can be signalled), dies with the launcher.
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(126);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    signal(SIGPIPE, SIG_DFL);
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    execve(program.c_str(), argv.data(), envp.data());
    const int e = errno;
    if (write(exec_report[1], &e, sizeof(e)) < 0) _exit(127);
    _exit(127);
  }
  close(out[1]);
  close(err[1]);
  close(exec_report[1]);
  if (pid < 0) {
    Log(std::string("fork: ") + std::strerror(errno));
    close(out[0]);
    close(err[0]);
    close(exec_report[0]);
    failed_ = true;
    BeginShutdown("cannot fork");
    return false;
  }
  setpgid(pid, pid);  // also here, so signalling the group cannot race the child's setpgid
  // The report pipe closes on a successful exec; a failed exec writes errno first.
  int exec_errno = 0;
  ssize_t got;
  do {
    got = read(exec_report[0], &exec_errno, sizeof(exec_errno));
  } while (got < 0 && errno == EINTR);
  close(exec_report[0]);

  for (int fd : {out[0], err[0]}) {
    fcntl(fd, F_SETFL, O_NONBLOCK);
    streams_.push_back(Stream{fd, i, ""});
  }
  p.pid = pid;
  p.start_time = now;
  p.wait_since = now;
  p.sigint_time = -1;
  p.sigkilled = false;
  p.last_heartbeat = now;
  p.watchdog_killed = false;
  ++p.starts;
  p.state = State::kStarting;
  if (got > 0) {
    Log("'" + p.spec.name + "': cannot execute " + program + ": " + std::strerror(exec_errno));
    Event("start", p, "pid=" + std::to_string(pid) + " exec-failed");
    return false;  // the exit (status 127) is handled like any other
  }
  if (p.log_fd >= 0)
    WriteAll(p.log_fd, "--- launcher: start #" + std::to_string(p.starts) + ", pid " +
                           std::to_string(pid) + " ---\n");
  Event("start", p, "pid=" + std::to_string(pid));
  Log("started '" + p.spec.name + "' (pid " + std::to_string(pid) + ")" +
      (p.starts > 1 ? ", restart " + std::to_string(p.starts - 1) : ""));
  if (p.spec.ready == "started" || p.is_logger) MarkReady(i, "started");
  return true;
}

void Runner::MarkReady(int i, const std::string& via) {
  Proc& p = procs_[i];
  if (p.state != State::kStarting) return;
  p.state = State::kReady;
  if (via != "started")
    Log("'" + p.spec.name + "' is ready (" + via + " after " + Seconds(NowS() - p.wait_since) +
        ")");
  p.ever_ready = true;
  Event("ready", p, "via=" + via);
}

void Runner::OnHeartbeatData(const lcm_recv_buf_t* rbuf, const char*, void* self) {
  auto* runner = static_cast<Runner*>(self);
  // On a keyed bus a forged heartbeat could keep a hung process from being restarted.
  std::size_t size = 0;
  std::string why;
  if (!runner->heartbeat_gate_->Pass("HEARTBEAT", rbuf->data, rbuf->data_size, &size, &why)) {
    // Said once, then every 1000th: a flood of forgeries must not flood the output.
    const int64_t refused = runner->heartbeat_gate_->refused();
    if (refused % 1000 == 1)
      runner->Log("refused heartbeat " + std::to_string(refused) + ": " + why);
    return;
  }
  heartbeat_t msg;
  // Schema-checked and guarded (quadsag/bus/wire.hpp): a malformed heartbeat is skipped, never
  // an exception or a huge allocation in the launcher.
  if (!bus::SafeDecode(rbuf->data, size, &msg, nullptr)) return;
  runner->OnHeartbeat(msg);
}

void Runner::OnHeartbeat(const heartbeat_t& msg) {
  const auto it = index_.find(msg.process);
  if (it == index_.end()) return;
  Proc& p = procs_[it->second];
  p.last_heartbeat = NowS();
  if (p.state == State::kStarting && p.spec.ready == "heartbeat")
    MarkReady(it->second, "heartbeat");
}

void Runner::OnExit(int i, int status) {
  Proc& p = procs_[i];
  const double now = NowS();
  const double run_time = now - p.start_time;
  // Whatever the leader left in its group goes with it.
  kill(-p.pid, SIGKILL);
  Event("exit", p, "pid=" + std::to_string(p.pid) + " status=" + std::to_string(status));
  const std::string how = DescribeStatus(status);
  p.pid = -1;
  if (!p.is_logger) last_exit_time_ = now;
  if (shutting_down_ || p.is_logger) {
    Log("'" + p.spec.name + "' stopped (" + how + ")");
    p.state = State::kDone;
    return;
  }
  const bool failed = !(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto delay = p.schedule->OnExit(failed, run_time);
  if (delay) {
    p.state = State::kBackoff;
    p.restart_at = now + *delay;
    char text[64];
    std::snprintf(text, sizeof(text), "%.3f", *delay);
    Log("'" + p.spec.name + "' ended (" + how + "); restarting in " + text + " s (restart " +
        std::to_string(p.schedule->restarts()) + " of at most " +
        std::to_string(p.spec.restart.max_restarts) + ")");
    Event("backoff", p, std::string("delay=") + text);
    return;
  }
  if (!failed) {
    Log("'" + p.spec.name + "' finished (" + how + ")");
    p.state = State::kDone;
    return;
  }
  p.state = State::kFailed;
  const std::string why =
      p.spec.restart.policy == "never"
          ? "restart policy is 'never'"
          : "gave up after " + std::to_string(p.schedule->restarts()) + " restarts";
  Log("'" + p.spec.name + "' failed for good (" + how + "; " + why + ")");
  Event("failed", p, "reason=exit");
  if (p.spec.required) {
    failed_ = true;
    BeginShutdown("required process '" + p.spec.name + "' failed");
  }
}

void Runner::Reap() {
  while (true) {
    int status = 0;
    const pid_t pid = waitpid(-1, &status, WNOHANG);
    if (pid <= 0) return;
    for (int i = 0; i < static_cast<int>(procs_.size()); ++i) {
      if (procs_[i].pid == pid) {
        OnExit(i, status);
        break;
      }
    }
    // Other pids are orphaned grandchildren handed to us as subreaper: just reaped.
  }
}

void Runner::EmitLine(int proc, const std::string& line) {
  const Proc& p = procs_[proc];
  if (p.log_fd >= 0) WriteAll(p.log_fd, line + "\n");
  std::string name = p.spec.name;
  name.resize(name_width_, ' ');
  WriteAll(STDOUT_FILENO, options_.color ? p.color + name + " |\033[0m " + line + "\n"
                                         : name + " | " + line + "\n");
}

void Runner::ReadStream(Stream* s) {
  char buf[8192];
  while (true) {
    const ssize_t n = read(s->fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return;  // EAGAIN: drained for now
    if (n == 0) {       // every writer is gone
      if (!s->partial.empty()) EmitLine(s->proc, s->partial);
      close(s->fd);
      s->fd = -1;
      return;
    }
    s->partial.append(buf, static_cast<std::size_t>(n));
    std::size_t begin = 0, nl;
    while ((nl = s->partial.find('\n', begin)) != std::string::npos) {
      EmitLine(s->proc, s->partial.substr(begin, nl - begin));
      begin = nl + 1;
    }
    s->partial.erase(0, begin);
    if (s->partial.size() > kMaxLineBytes) {
      EmitLine(s->proc, s->partial);
      s->partial.clear();
    }
  }
}

bool Runner::AnyRunning(bool include_logger) const {
  for (const auto& p : procs_)
    if (p.pid > 0 && (include_logger || !p.is_logger)) return true;
  return false;
}

void Runner::BeginShutdown(const std::string& reason) {
  if (shutting_down_) return;
  shutting_down_ = true;
  Log("shutting down: " + reason);
  if (events_fd_ >= 0) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "%.6f", NowS());
    WriteAll(events_fd_, std::string(stamp) + " shutdown - reason=" + reason + "\n");
  }
  for (auto& p : procs_)
    if (p.pid <= 0 && p.state != State::kFailed) p.state = State::kDone;
}

void Runner::StopStep(double now) {
  // SIGINT a process once nothing that depends on it is still running (reverse dependency
  // order), SIGKILL its group when the grace period has passed.
  for (int k = static_cast<int>(order_.size()) - 1; k >= 0; --k) {
    Proc& p = procs_[order_[k]];
    if (p.pid <= 0) continue;
    if (p.sigint_time < 0) {
      bool dependent_alive = false;
      for (const auto& q : procs_) {
        if (q.pid <= 0 || q.is_logger) continue;
        for (const auto& dep : q.spec.depends_on) dependent_alive |= dep == p.spec.name;
      }
      if (dependent_alive) continue;
      kill(-p.pid, SIGINT);
      p.sigint_time = now;
      Event("sigint", p, "pid=" + std::to_string(p.pid));
    } else if (!p.sigkilled && now - p.sigint_time >= graph_.shutdown_grace_s) {
      Log("'" + p.spec.name + "' ignored SIGINT for " + Seconds(graph_.shutdown_grace_s) +
          ": SIGKILL");
      kill(-p.pid, SIGKILL);
      p.sigkilled = true;
      Event("sigkill", p, "pid=" + std::to_string(p.pid));
    }
  }
  // The recorder goes last, gently: killed hard it loses the tail of the log.
  if (logger_ >= 0 && !AnyRunning(false)) {
    Proc& l = procs_[logger_];
    if (l.pid > 0 && l.sigint_time < 0 && now - last_exit_time_ >= kLoggerSettleS) {
      kill(-l.pid, SIGINT);
      l.sigint_time = now;
      Event("sigint", l, "pid=" + std::to_string(l.pid));
    } else if (l.pid > 0 && l.sigint_time >= 0 && !l.sigkilled &&
               now - l.sigint_time >= kLoggerStopTimeoutS) {
      Log("lcm-logger did not stop within " + Seconds(kLoggerStopTimeoutS) +
          ": SIGKILL (the log may miss its tail)");
      kill(-l.pid, SIGKILL);
      l.sigkilled = true;
      Event("sigkill", l, "pid=" + std::to_string(l.pid));
    }
  }
}

void Runner::Step(double now) {
  if (shutting_down_) {
    StopStep(now);
    return;
  }
  if (options_.duration_s && now - start_time_ >= *options_.duration_s) {
    BeginShutdown("--duration " + Seconds(*options_.duration_s) + " reached");
    StopStep(now);
    return;
  }
  for (int i : order_) {
    Proc& p = procs_[i];
    if (p.state == State::kWaiting) {
      bool deps_ready = true;
      std::string dead_dep;
      for (const auto& dep : p.spec.depends_on) {
        const Proc& d = procs_[index_.at(dep)];
        deps_ready &= d.ever_ready;
        if (!d.ever_ready && (d.state == State::kFailed || d.state == State::kDone)) dead_dep = dep;
      }
      if (deps_ready) {
        Start(i);
      } else if (!dead_dep.empty()) {
        // Its dependency ended without ever being ready: waiting longer cannot help.
        Log("'" + p.spec.name + "' cannot start: its dependency '" + dead_dep +
            "' ended without becoming ready");
        Event("failed", p, "reason=dependency dependency=" + dead_dep);
        p.state = State::kFailed;
        if (p.spec.required) {
          failed_ = true;
          BeginShutdown("required process '" + p.spec.name + "' cannot start");
          return;
        }
      }
    } else if (p.state == State::kBackoff && now >= p.restart_at) {
      Start(i);
    } else if (p.state == State::kStarting && p.spec.ready == "heartbeat" &&
               now - p.wait_since >= p.spec.ready_timeout_s) {
      Log("'" + p.spec.name + "' sent no HEARTBEAT within " + Seconds(p.spec.ready_timeout_s) +
          " (ready: heartbeat; the heartbeat's 'process' field must be '" + p.spec.name + "')");
      Event("failed", p, "reason=ready-timeout");
      p.state = State::kFailed;
      failed_ = true;
      BeginShutdown("'" + p.spec.name + "' never became ready");
      return;
    } else if (p.state == State::kReady && p.local && p.pid > 0 && !p.watchdog_killed &&
               p.spec.heartbeat_timeout_s > 0 &&
               now - p.last_heartbeat >= p.spec.heartbeat_timeout_s) {
      // Stopped or hung: a SIGKILL reaches a stopped process too; the exit is then handled
      // like a crash (restart policy).
      Log("'" + p.spec.name + "' sent no HEARTBEAT for " + Seconds(now - p.last_heartbeat) +
          " (heartbeat_timeout_s " + Seconds(p.spec.heartbeat_timeout_s) + "): SIGKILL");
      char age[32];
      std::snprintf(age, sizeof(age), "%.3f", now - p.last_heartbeat);
      Event("stale", p, "pid=" + std::to_string(p.pid) + " age=" + age);
      kill(-p.pid, SIGKILL);
      p.watchdog_killed = true;
    }
    if (shutting_down_) return;
  }
  // Nothing left to run or to wait for: done.
  bool active = false;
  for (int i : order_) {
    const Proc& p = procs_[i];
    if (!p.local) continue;
    active |= p.pid > 0 || p.state == State::kBackoff || p.state == State::kWaiting;
  }
  if (!active) BeginShutdown("every local process has ended");
}

double Runner::NextDeadline(double now) const {
  double next = now + 0.5;  // periodic wake-up bounds every wait
  for (const auto& p : procs_) {
    if (p.state == State::kBackoff) next = std::min(next, p.restart_at);
    if (p.state == State::kStarting && p.spec.ready == "heartbeat")
      next = std::min(next, p.wait_since + p.spec.ready_timeout_s);
    if (p.pid > 0 && p.sigint_time >= 0)
      next = std::min(next, p.sigint_time + graph_.shutdown_grace_s);
    if (p.state == State::kReady && p.pid > 0 && p.spec.heartbeat_timeout_s > 0)
      next = std::min(next, p.last_heartbeat + p.spec.heartbeat_timeout_s);
  }
  if (options_.duration_s) next = std::min(next, start_time_ + *options_.duration_s);
  if (shutting_down_ && logger_ >= 0) next = std::min(next, last_exit_time_ + kLoggerSettleS);
  return std::max(next, now);
}

void Runner::KillStrays() {
  // Anything still parented to us (a grandchild that left its process group) is killed.
  const pid_t self = getpid();
  DIR* dir = opendir("/proc");
  if (!dir) return;
  std::vector<pid_t> strays;
  while (dirent* e = readdir(dir)) {
    const pid_t pid = static_cast<pid_t>(std::atoi(e->d_name));
    if (pid <= 0) continue;
    FILE* f = std::fopen(("/proc/" + std::string(e->d_name) + "/stat").c_str(), "r");
    if (!f) continue;
    char buf[512] = {0};
    const std::size_t n = std::fread(buf, 1, sizeof(buf) - 1, f);
    std::fclose(f);
    const char* close_paren = std::strrchr(buf, ')');  // the name may contain spaces
    if (n == 0 || !close_paren) continue;
    char state = 0;
    int ppid = 0;
    if (std::sscanf(close_paren + 1, " %c %d", &state, &ppid) == 2 && ppid == self)
      strays.push_back(pid);
  }
  closedir(dir);
  for (pid_t pid : strays) {
    Log("killing stray process " + std::to_string(pid));
    kill(pid, SIGKILL);
  }
  const double deadline = NowS() + kReapTimeoutS;
  while (NowS() < deadline) {
    const pid_t pid = waitpid(-1, nullptr, WNOHANG);
    if (pid < 0) break;  // ECHILD: nothing left
    if (pid == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int Runner::Run() {
  if (!Setup()) return kExitUsage;
  Log("graph '" + graph_.name + "' from " + options_.graph_file + ", run directory " +
      options_.run_dir + ", LCM " + options_.lcm_url);
  if (logger_ >= 0) {
    Start(logger_);
    // Give the recorder a moment to subscribe so the first heartbeats are in the log.
    const std::string log = options_.run_dir + "/bus.lcmlog";
    const double until = NowS() + 2.0;
    while (NowS() < until && access(log.c_str(), F_OK) != 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const int lcm_fd = lcm_.getFileno();
  double kill_all_deadline = -1;
  while (true) {
    const double now = NowS();
    Step(now);
    if (shutting_down_ && !AnyRunning(true)) break;
    if (kill_all_deadline > 0 && now > kill_all_deadline) {
      Log("children still alive " + Seconds(kReapTimeoutS) + " after SIGKILL");
      failed_ = true;
      break;
    }

    std::vector<pollfd> fds;
    fds.push_back({signal_fd_, POLLIN, 0});
    fds.push_back({lcm_fd, POLLIN, 0});
    for (const auto& s : streams_)
      if (s.fd >= 0) fds.push_back({s.fd, POLLIN, 0});
    const int timeout_ms = static_cast<int>(std::ceil((NextDeadline(now) - now) * 1000.0));
    const int ready = poll(fds.data(), fds.size(), std::max(timeout_ms, 1));
    if (ready < 0 && errno != EINTR) {
      Log(std::string("poll: ") + std::strerror(errno));
      failed_ = true;
      break;
    }
    if (fds[0].revents & POLLIN) {
      signalfd_siginfo info{};
      while (read(signal_fd_, &info, sizeof(info)) == sizeof(info)) {
        if (info.ssi_signo == SIGCHLD) continue;
        // The first stop request asks for the orderly stop, also when the launcher already
        // began one itself (a required process failed): only a second request means now, so
        // a runner stopping a graph that is stopping anyway never costs the log its tail.
        ++stop_signals_;
        if (!shutting_down_) {
          BeginShutdown(std::string("signal ") + strsignal(static_cast<int>(info.ssi_signo)));
        } else if (stop_signals_ == 1) {
          Log(std::string("signal ") + strsignal(static_cast<int>(info.ssi_signo)) +
              ": already stopping in order");
        } else if (kill_all_deadline < 0) {
          // A second request means now: no more grace.
          Log("second stop request: SIGKILL to everything");
          for (auto& p : procs_) {
            if (p.pid <= 0) continue;
            kill(-p.pid, SIGKILL);
            p.sigkilled = true;
            Event("sigkill", p, "pid=" + std::to_string(p.pid));
          }
          kill_all_deadline = NowS() + kReapTimeoutS;
        }
      }
    }
    Reap();  // every pass: a SIGCHLD coalesced with another signal is never missed
    // Every datagram on the group wakes us, heartbeat or not: drain a batch per wake-up.
    if (fds[1].revents & POLLIN)
      for (int k = 0; k < 256 && lcm_.handleTimeout(0) > 0; ++k) {
      }
    for (auto& s : streams_)
      if (s.fd >= 0) ReadStream(&s);
    std::erase_if(streams_, [](const Stream& s) { return s.fd < 0; });
  }
  // Flush what the children wrote last (pipes stay readable after their writers died).
  for (auto& s : streams_) {
    if (s.fd >= 0) {
      fcntl(s.fd, F_SETFL, 0);
      ReadStream(&s);
    }
  }
  KillStrays();
  Log(failed_ ? "done, with failures" : "done");
  if (events_fd_ >= 0) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "%.6f", NowS());
    WriteAll(events_fd_, std::string(stamp) + " done - status=" + (failed_ ? "1" : "0") + "\n");
  }
  return failed_ ? kExitProcessFailed : kExitOk;
}

}  // namespace

std::string ResolveLcmUrl(const std::string& flag, const char* env, const std::string& graph) {
  if (!flag.empty()) return flag;
  if (env && *env) return env;
  if (!graph.empty()) return graph;
  return kDefaultUrl;
}

bool ResolveBusKeyFile(const std::string& flag, const char* env, const std::string& graph,
                       std::string* resolved, std::string* error, std::optional<bus::BusKey>* key) {
  std::string path = !flag.empty() ? flag : (env != nullptr && *env != '\0') ? env : graph;
  resolved->clear();
  if (key != nullptr) key->reset();
  if (path.empty()) return true;
  if (path.rfind("~/", 0) == 0) {
    const char* home = std::getenv("HOME");
    if (home == nullptr || *home == '\0') {
      *error = "bus key file '" + path + "': HOME is not set to expand '~'";
      return false;
    }
    path = std::string(home) + path.substr(1);
  }
  char real[PATH_MAX];
  if (realpath(path.c_str(), real) == nullptr) {
    *error = "bus key file '" + path + "': " + std::strerror(errno);
    return false;
  }
  if (const std::string repo = bus::GitCheckoutHolding(real); !repo.empty()) {
    *error = "bus key file '" + std::string(real) + "' is inside the git checkout " + repo +
             ": keep keys outside the repository";
    return false;
  }
  bus::BusKey loaded{};
  if (!bus::LoadBusKey(real, &loaded, error)) return false;
  *resolved = real;
  if (key != nullptr) *key = loaded;
  return true;
}

std::string WithTtlZero(const std::string& url) {
  if (url.rfind("udpm://", 0) != 0) return url;
  const auto q = url.find('?');
  if (q == std::string::npos) return url + "?ttl=0";
  std::string base = url.substr(0, q + 1);
  std::string rest = url.substr(q + 1);
  std::string out;
  bool had_ttl = false;
  std::size_t begin = 0;
  while (begin <= rest.size()) {
    std::size_t end = rest.find('&', begin);
    if (end == std::string::npos) end = rest.size();
    std::string opt = rest.substr(begin, end - begin);
    if (opt.rfind("ttl=", 0) == 0) {
      opt = "ttl=0";
      had_ttl = true;
    }
    if (!opt.empty()) out += (out.empty() ? "" : "&") + opt;
    begin = end + 1;
  }
  if (!had_ttl) out += (out.empty() ? "" : "&") + std::string("ttl=0");
  return base + out;
}

int RunGraph(const Graph& graph, const LaunchOptions& options) {
  Runner runner(graph, options);
  return runner.Run();
}

}  // namespace quadsag::launcher
