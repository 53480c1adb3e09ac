#pragma once
// Typed subscriber: checks each datagram against the schema (quadsag/bus/wire.hpp), decodes it
// into a message it owns (no allocation for fixed-size types), runs the message type's
// validation hook, counts rejects and decode errors, and keeps the latest valid message with its
// receive time. An optional callback sees every valid message in order. Before any of that, the
// datagram's trailer is checked (quadsag/bus/auth.hpp): on a keyed bus an unsigned, forged or
// replayed datagram is a counted drop; on any bus a second sender on the channel is a warning.
#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <type_traits>

#include "quadsag/bus/auth.hpp"
#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/counters.hpp"
#include "quadsag/bus/validate.hpp"
#include "quadsag/bus/wire.hpp"

namespace quadsag::bus {

template <class Msg>
class Subscriber final : public CountedChannel {
 public:
  using Callback = std::function<void(const Msg&)>;
  using Validator = bool (*)(const Msg&, std::string*);

  // `queue_capacity`: messages LCM may buffer for this subscriber between two Handle() calls;
  // LCM drops the newest beyond it (its default of 30 is too small for 1 kHz state).
  Subscriber(
      Bus& bus, std::string channel, int queue_capacity = 200, Callback callback = {},
      Validator validator = [](const Msg& m, std::string* why) { return Validate(m, why); })
      : bus_(bus),
        channel_(std::move(channel)),
        callback_(std::move(callback)),
        validator_(validator),
        guard_(channel_, bus_.auth().key()) {
    // A plain function with a context pointer: LCM 1.3.1's member-function subscribe trips the
    // sanitizers (misaligned member access in its handler wrapper).
    subscription_ = bus_.lcm().subscribeFunction(channel_, &Subscriber::Trampoline, this);
    if (subscription_ != nullptr) subscription_->setQueueCapacity(queue_capacity);
  }
  ~Subscriber() override {
    if (subscription_ != nullptr) bus_.lcm().unsubscribe(subscription_);
  }
  Subscriber(const Subscriber&) = delete;
  Subscriber& operator=(const Subscriber&) = delete;

  bool ok() const { return subscription_ != nullptr; }
  bool has_message() const { return counters_.messages > 0; }
  // The latest valid message (default-constructed before the first).
  const Msg& latest() const { return latest_; }
  // The newest valid message stamped strictly before `utime` (of the latest two), or nullptr.
  // A process answering ROBOT_STATE(t) uses this for inputs other processes computed from the
  // same state: whether their answer to t has arrived is a race, their answer to t - 1 is
  // settled (the simulator in lockstep waited for it). This makes multi-process runs
  // reproducible; the cost is one input period of latency.
  const Msg* LatestBefore(int64_t utime) const {
    if (counters_.messages >= 1 && latest_.utime < utime) return &latest_;
    if (counters_.messages >= 2 && previous_.utime < utime) return &previous_;
    return nullptr;
  }
  // Receive time (LCM's receive timestamp, wall clock microseconds) of the latest valid message.
  int64_t latest_receive_utime() const { return latest_receive_utime_; }
  // True once per new valid message since the last call.
  bool TakeNew() {
    const bool fresh = counters_.messages != taken_;
    taken_ = counters_.messages;
    return fresh;
  }

  // Rejects (and counts) messages stamped more than `behind_us` before or `ahead_us` after
  // now(): for inputs that answer a clock this process owns (the simulator's commands answer
  // the states it published, so none may be ahead of its time).
  void RejectStampsOutside(std::function<int64_t()> now, int64_t behind_us, int64_t ahead_us) {
    stamp_now_ = std::move(now);
    stamp_behind_us_ = behind_us;
    stamp_ahead_us_ = ahead_us;
  }

  // Inputs from other processes carry the same robot clock. Once this process's clock is
  // established (from its ROBOT_STATE or CAMERA), a message stamped more than `behind_us` before
  // or `ahead_us` after it is refused and counted: a flood of garbage stamped 0 or 1000 s ahead
  // never replaces the latest real message. Default: the clock's tolerance (1 s) both ways;
  // a reply stamped with its request's time (GRASP_CANDIDATES) may be older.
  void SetClockWindow(int64_t behind_us, int64_t ahead_us) {
    clock_behind_us_ = behind_us;
    clock_ahead_us_ = ahead_us;
  }

  // The clock of RejectStampsOutside restarted, from `old_clock_us` to `new_clock_us` (the
  // simulator's RESET): for the clock's next tolerance, stamps within the tolerance of
  // `old_clock_us` come from before the restart (commands in flight, senders whose clocks have
  // not restarted yet) and are counted as restart_drops, not rejected. A restart of the bus's
  // robot clock is noted the same way without a call.
  void NoteClockRestart(int64_t old_clock_us, int64_t new_clock_us, int64_t tolerance_us) {
    stale_epoch_end_us_ = old_clock_us;
    stale_epoch_until_us_ = new_clock_us + tolerance_us;
    stale_epoch_tolerance_us_ = tolerance_us;
    stale_epoch_ = true;
  }

  const std::string& channel() const override { return channel_; }
  const ChannelCounters& counters() const override { return counters_; }
  const std::string& last_error() const override { return last_error_; }

 private:
  static void Trampoline(const lcm::ReceiveBuffer* rbuf, const std::string& channel,
                         Subscriber* self) {
    self->OnRaw(rbuf, channel);
  }
  void OnRaw(const lcm::ReceiveBuffer* rbuf, const std::string& /*channel*/) {
    std::size_t size = 0;
    const auto verdict = guard_.Check(static_cast<const uint8_t*>(rbuf->data), rbuf->data_size,
                                      WallClockUs(), &size, &last_error_);
    counters_.publishers = static_cast<uint64_t>(guard_.active_publishers());
    if (verdict != ChannelGuard::Verdict::kAccept) {
      // Stopping is always safe: an E-stop ENGAGE is obeyed even unsigned (a forged one can only
      // stop the robot); its RESET and RELEASED must be signed.
      if constexpr (std::is_same_v<Msg, estop_t>) {
        if (SafeDecode(rbuf->data, size, &scratch_, nullptr) &&
            scratch_.command == estop_t::ENGAGE && Validate(scratch_, &last_error_)) {
          ++counters_.unauthenticated;
          Deliver(rbuf);
          return;
        }
      }
      ++(verdict == ChannelGuard::Verdict::kReplayed ? counters_.replayed
                                                     : counters_.unauthenticated);
      return;
    }
    // Heartbeats and E-stops have many senders by design.
    if constexpr (!std::is_same_v<Msg, heartbeat_t> && !std::is_same_v<Msg, estop_t>) {
      std::string warning;
      if (guard_.TakeSecondPublisher(&warning))
        std::fprintf(stderr, "warning: %s\n", warning.c_str());
    }
    // Checked against the schema before the generated decoder allocates anything; a malformed
    // datagram (negative length, huge count, truncated, wrong type) is a counted drop.
    if (!SafeDecode(rbuf->data, size, &scratch_, &last_error_)) {
      ++counters_.decode_errors;
      return;
    }
    if (validator_ != nullptr && !validator_(scratch_, &last_error_)) {
      ++counters_.rejected;
      return;
    }
    // The driver's stamps keep the process's robot clock: one that jumps is refused, never
    // moves the clock, and never reaches a controller, scheduler or loop statistic.
    // The driver's stream also only moves forward (sim/DRIVER_CONTRACT.md): a stamp not after
    // this channel's latest is refused unless the clock just accepted a restart or a jump.
    if constexpr (std::is_same_v<Msg, robot_state_t> || std::is_same_v<Msg, camera_frame_t>) {
      const int64_t resets = bus_.clock().restarts() + bus_.clock().jumps();
      if (!bus_.clock().Offer(scratch_.utime, &last_error_)) {
        last_error_ = std::string(Msg::getTypeName()) + ": " + last_error_;
        ++counters_.rejected;
        return;
      }
      const bool clock_reset = bus_.clock().restarts() + bus_.clock().jumps() != resets;
      if (!clock_reset && counters_.messages > 0 && scratch_.utime <= latest_.utime) {
        last_error_ = std::string(Msg::getTypeName()) + ": utime " +
                      std::to_string(scratch_.utime) + " is not after the latest (" +
                      std::to_string(latest_.utime) + ")";
        ++counters_.rejected;
        return;
      }
      // A state must be one the robot can reach from the latest. Three in a row that continue
      // each other are taken anyway: the robot was moved (a teleport in a test), or the latest
      // was itself a forgery that slipped through first.
      if constexpr (std::is_same_v<Msg, robot_state_t>) {
        if (!clock_reset && counters_.messages > 0 &&
            !StateContinues(latest_, scratch_, &last_error_)) {
          const bool chained = detached_count_ > 0 && scratch_.utime > detached_.utime &&
                               StateContinues(detached_, scratch_, nullptr);
          detached_count_ = chained ? detached_count_ + 1 : 1;
          detached_ = scratch_;
          if (detached_count_ < kChainToAccept) {
            ++counters_.rejected;
            return;
          }
        }
        detached_count_ = 0;
      }
    }
    if (stamp_now_) {
      const int64_t now = stamp_now_();
      if (!StampInWindow(scratch_.utime, now, stamp_behind_us_, stamp_ahead_us_, "the clock")) {
        ++(FromBeforeRestart(scratch_.utime, now) ? counters_.restart_drops : counters_.rejected);
        return;
      }
    }
    // Heartbeats may carry 0 (no state seen yet); SIM_CONTROL and ESTOP are not on the robot
    // clock (an E-stop must never be refused for its stamp).
    if constexpr (!std::is_same_v<Msg, robot_state_t> && !std::is_same_v<Msg, camera_frame_t> &&
                  !std::is_same_v<Msg, heartbeat_t> && !std::is_same_v<Msg, sim_control_t> &&
                  !std::is_same_v<Msg, estop_t>) {
      const RobotClock& clock = bus_.clock();
      if (!stamp_now_ && clock.established() &&
          !StampInWindow(scratch_.utime, clock.now_us(),
                         clock_behind_us_ < 0 ? clock.tolerance_us() : clock_behind_us_,
                         clock_ahead_us_ < 0 ? clock.tolerance_us() : clock_ahead_us_,
                         "the robot clock")) {
        if (clock.restarts() + clock.jumps() != clock_resets_seen_) {
          clock_resets_seen_ = clock.restarts() + clock.jumps();
          NoteClockRestart(clock.previous_us(), clock.restarted_at_us(), clock.tolerance_us());
        }
        // Or stamped after a restart of the driver's clock that this process is part way through
        // taking (its clock channel is slower than the sender's: CAMERA at 15 Hz, ROBOT_STATE at
        // 1 kHz; the detector refused the supervisor's DETECTOR_TARGET at each reset).
        ++(clock.Pending(scratch_.utime) || FromBeforeRestart(scratch_.utime, clock.now_us())
               ? counters_.restart_drops
               : counters_.rejected);
        return;
      }
    }
    Deliver(rbuf);
  }

  void Deliver(const lcm::ReceiveBuffer* rbuf) {
    // Rotate the three buffers without copying: scratch -> latest -> previous -> scratch.
    std::swap(previous_, latest_);
    std::swap(latest_, scratch_);
    latest_receive_utime_ = rbuf->recv_utime;
    ++counters_.messages;
    if (callback_) callback_(latest_);
  }

  // A stamp within the tolerance of the clock's value before its latest restart, while the clock
  // is within its tolerance after it.
  bool FromBeforeRestart(int64_t utime, int64_t now) {
    if (!stale_epoch_) return false;
    if (now > stale_epoch_until_us_) {
      stale_epoch_ = false;
      return false;
    }
    const uint64_t d =
        utime >= stale_epoch_end_us_
            ? static_cast<uint64_t>(utime) - static_cast<uint64_t>(stale_epoch_end_us_)
            : static_cast<uint64_t>(stale_epoch_end_us_) - static_cast<uint64_t>(utime);
    return d <= static_cast<uint64_t>(stale_epoch_tolerance_us_);
  }

  bool StampInWindow(int64_t utime, int64_t now, int64_t behind_us, int64_t ahead_us,
                     const char* clock_name) {
    // In unsigned arithmetic: any int64 stamp, INT64_MAX included, compares without overflow.
    const uint64_t ahead =
        utime > now ? static_cast<uint64_t>(utime) - static_cast<uint64_t>(now) : 0;
    const uint64_t behind =
        utime < now ? static_cast<uint64_t>(now) - static_cast<uint64_t>(utime) : 0;
    if (ahead <= static_cast<uint64_t>(ahead_us) && behind <= static_cast<uint64_t>(behind_us))
      return true;
    last_error_ = std::string(Msg::getTypeName()) + ": utime " + std::to_string(utime) + " is " +
                  std::to_string(ahead > 0 ? ahead : behind) + " us " +
                  (ahead > 0 ? "ahead of " : "behind ") + clock_name + " (" + std::to_string(now) +
                  "), outside the window of -" + std::to_string(behind_us) + "/+" +
                  std::to_string(ahead_us) + " us";
    return false;
  }

  Bus& bus_;
  std::string channel_;
  Callback callback_;
  Validator validator_;
  ChannelGuard guard_;
  lcm::Subscription* subscription_ = nullptr;
  Msg scratch_{};
  Msg latest_{};
  Msg previous_{};
  int64_t latest_receive_utime_ = 0;
  uint64_t taken_ = 0;
  ChannelCounters counters_;
  std::string last_error_;
  std::function<int64_t()> stamp_now_;
  int64_t stamp_behind_us_ = 0;
  int64_t stamp_ahead_us_ = 0;
  // Rejected states that continue each other (robot_state_t only; sized once, no allocation).
  static constexpr int kChainToAccept = 3;
  std::conditional_t<std::is_same_v<Msg, robot_state_t>, robot_state_t, char> detached_{};
  int detached_count_ = 0;
  // A restart of the clock the stamps are judged by: the clock before it, and how long
  // stamps near that value count as restart_drops (NoteClockRestart).
  bool stale_epoch_ = false;
  int64_t stale_epoch_end_us_ = 0;
  int64_t stale_epoch_until_us_ = 0;
  int64_t stale_epoch_tolerance_us_ = 0;
  int64_t clock_resets_seen_ = 0;
  int64_t clock_behind_us_ = -1;  // < 0: the robot clock's tolerance
  int64_t clock_ahead_us_ = -1;
};

}  // namespace quadsag::bus
