#pragma once
// The emergency stop as each process keeps it (sim/DRIVER_CONTRACT.md, "E-stop"). The driver is
// the authority: it latches on ENGAGE and lets go on RESET, answering RELEASED. Every other
// process latches on ENGAGE (from anyone, the driver's 10 Hz repeat included) and lets go only
// on the driver's RELEASED, so a node never resumes while the robot is still stopped.
#include <cstdint>
#include <string>

#include "quadsag/bus/bus.hpp"
#include "quadsag/bus/heartbeat.hpp"
#include "quadsag/bus/publisher.hpp"
#include "quadsag/bus/subscriber.hpp"
#include "quadsag/estop_t.hpp"

namespace quadsag::bus {

enum class EstopRole { kDriver, kNode };

enum class EstopEvent { kNone, kEngaged, kReleased };

// The latch alone: no I/O, so it is tested and replayed like any algorithm.
class EstopLatch {
 public:
  explicit EstopLatch(EstopRole role) : role_(role) {}

  // Applies one (validated) message; kEngaged or kReleased when the latch changed.
  EstopEvent Apply(const estop_t& m);

  bool engaged() const { return engaged_; }
  EstopRole role() const { return role_; }
  const std::string& engaged_by() const { return engaged_by_; }  // source of the first ENGAGE
  const std::string& reason() const { return reason_; }
  // "E-stop engaged by 'SOURCE' (REASON)", or "" when released.
  std::string Describe() const;
  const int64_t& engages() const { return engages_; }
  const int64_t& releases() const { return releases_; }
  const int64_t& reset_requests() const { return reset_requests_; }  // driver: RESETs received

 private:
  EstopRole role_;
  bool engaged_ = false;
  std::string engaged_by_, reason_;
  int64_t engages_ = 0, releases_ = 0, reset_requests_ = 0;
};

// The latch on the ESTOP channel. Construct it before the subscribers whose callbacks read it.
class Estop {
 public:
  Estop(Bus& bus, EstopRole role, std::string process_name);

  bool engaged() const { return latch_.engaged(); }
  const EstopLatch& latch() const { return latch_; }
  // True once per engagement / release since the last call.
  bool TakeEngaged();
  bool TakeReleased();
  // Driver: true once per RESET received since the last call (it answers each with RELEASED
  // when it is released, before or by that RESET, so `sag estop --reset` always hears an
  // answer; not while an ENGAGE that came after the RESET holds it).
  bool TakeResetRequest();

  // Publishes `command` from this process (source = its name); false if it could not be sent.
  bool Send(int8_t command, const std::string& reason = "");
  // Heartbeat counters: estop_engages, estop_releases (and the channel's drops).
  void Track(HeartbeatPublisher* heartbeat) const;

 private:
  void OnMessage(const estop_t& m);

  std::string name_;
  EstopLatch latch_;
  int64_t taken_engages_ = 0, taken_releases_ = 0, taken_resets_ = 0;
  Publisher<estop_t> publisher_;
  Subscriber<estop_t> subscriber_;
};

}  // namespace quadsag::bus
