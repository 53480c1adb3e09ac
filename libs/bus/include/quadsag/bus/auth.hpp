#pragma once
// The bus's datagram trailer, and the authenticated bus built on it.
//
// Every datagram a bus::Publisher sends is the LCM encoding followed by a trailer:
//
//   sequence  u64 big-endian   strictly increasing per sender: max(previous + 1, wall clock us)
//   source    u32 big-endian   the sender's id (process name, host, pid and start time hashed)
//   mac       32 bytes         HMAC-SHA256, only on a keyed bus (see below)
//   magic     8 bytes          "QSAG" + "tr01" (unsigned) or "QSAG" + "mac1" (signed)
//
// LCM decoders stop at the end of the message and never look at what follows, so lcm-spy,
// lcm-logger and older logs (no trailer) keep working. The source id lets a subscriber see a
// second publisher on its channel.
//
// With a key (a 32-byte secret in a file outside the repository, `tools/sag keygen`), the mac is
// HMAC-SHA256(key, channel NUL payload sequence source). A keyed subscriber drops, and counts, an
// unsigned or badly signed datagram ("unauthenticated"), and one whose sequence is not after the
// latest of its sender on that channel or is more than kFreshnessUs away from its own wall
// clock ("replayed"): a forged message, however valid it looks, never reaches a node.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace quadsag::bus {

inline constexpr std::size_t kMacBytes = 32;
inline constexpr std::size_t kTrailerMagicBytes = 8;
inline constexpr std::size_t kUnsignedTrailerBytes = 8 + 4 + kTrailerMagicBytes;
inline constexpr std::size_t kSignedTrailerBytes = kUnsignedTrailerBytes + kMacBytes;
// A keyed receiver refuses a sequence (the sender's wall clock) further than this from its own:
// what bounds a replay to a receiver that has never heard the sender (it just restarted). The
// machines of one robot keep their clocks together (chrony) far better than this.
inline constexpr int64_t kFreshnessUs = 3'000'000;

struct Trailer {
  bool present = false;
  bool is_signed = false;
  uint64_t sequence = 0;
  uint32_t source = 0;
  const uint8_t* mac = nullptr;  // points into the datagram; valid while it is
  std::size_t payload_size = 0;  // bytes of the LCM message before the trailer
};

// Splits a datagram into the LCM message and the trailer. Without a trailer (another LCM
// program, an older log), the whole datagram is the message and `present` is false.
Trailer ParseTrailer(const void* data, std::size_t size);

using BusKey = std::array<uint8_t, 32>;

// A key file holds the key as 64 hex digits (whitespace around them is ignored). Loading fails
// with a specific reason for a missing file, a malformed key, or a file others can read.
bool ParseBusKey(std::string_view text, BusKey* key, std::string* error);
bool LoadBusKey(const std::string& path, BusKey* key, std::string* error);
// Writes a new random key to `path` with mode 0600; refuses to overwrite an existing file.
bool WriteNewBusKey(const std::string& path, std::string* error);
// The git checkout (a folder with .git) that holds `path`, walking up from its folder; "" if
// none. A key must never be where it can be committed (keygen and the launcher refuse it).
std::string GitCheckoutHolding(const std::string& path);

int64_t WallClockUs();

// The sender's side: one per process (Bus owns it). Thread-safe: the sequence is atomic and
// every Publisher keeps its own MAC state (a Mac).
class BusAuth {
 public:
  BusAuth(uint32_t source, std::optional<BusKey> key);

  bool keyed() const { return key_.has_value(); }
  uint32_t source() const { return source_; }
  const std::optional<BusKey>& key() const { return key_; }
  // The next sequence number: strictly increasing, and the wall clock in microseconds whenever
  // the clock is ahead of the last one (so a restarted sender continues above its old numbers).
  uint64_t NextSequence();

 private:
  uint32_t source_;
  std::optional<BusKey> key_;
  std::atomic<uint64_t> last_sequence_{0};
};

// A source id for this process: FNV-1a of `name`, the host, the pid and the start time.
uint32_t MakeSourceId(std::string_view name);

// HMAC-SHA256 over (channel, NUL, payload, sequence, source) with a key set once; no allocation
// per message once constructed. Not thread-safe: one per Publisher or receiver.
class Mac {
 public:
  explicit Mac(const BusKey& key);
  ~Mac();
  Mac(const Mac&) = delete;
  Mac& operator=(const Mac&) = delete;
  // False only when the crypto library fails (reported in *why).
  bool Compute(std::string_view channel, const uint8_t* payload, std::size_t payload_size,
               const uint8_t* sequence_and_source, uint8_t out[kMacBytes], std::string* why);

 private:
  struct State;
  std::unique_ptr<State> state_;
};

// Appends the trailer to the message in buffer[0, payload_size); `buffer` must hold
// payload_size + kSignedTrailerBytes (the larger trailer). Returns the datagram's size, or 0 (with
// *why) when the MAC could not be computed. `mac` is null on an unkeyed bus.
std::size_t Seal(BusAuth& auth, Mac* mac, std::string_view channel, uint8_t* buffer,
                 std::size_t payload_size, std::string* why);

// The receiver's side for one channel: checks the trailer, remembers the latest sequence of up
// to kMaxSources senders, and counts how many sent within the last kActiveUs.
class ChannelGuard {
 public:
  enum class Verdict { kAccept, kUnauthenticated, kReplayed };
  static constexpr int kMaxSources = 8;
  static constexpr int64_t kActiveUs = 1'000'000;

  // `key` empty: an open bus, where every datagram is accepted and the trailer only counts
  // publishers.
  ChannelGuard(std::string channel, const std::optional<BusKey>& key);
  ~ChannelGuard();
  ChannelGuard(ChannelGuard&&) noexcept;
  ChannelGuard& operator=(ChannelGuard&&) noexcept;

  // Checks one datagram. On kAccept, *payload_size is the LCM message's size. `now_us` is the
  // receiver's wall clock. On a refusal *why says which check failed.
  Verdict Check(const uint8_t* data, std::size_t size, int64_t now_us, std::size_t* payload_size,
                std::string* why);

  bool keyed() const { return mac_ != nullptr; }
  // Senders seen within kActiveUs of the latest accepted datagram (at most kMaxSources).
  int active_publishers() const { return active_; }
  // True once each time the number of active senders rises above one; *why names them.
  bool TakeSecondPublisher(std::string* why);

 private:
  struct Source {
    uint32_t id = 0;
    uint64_t last_sequence = 0;
    int64_t last_seen_us = 0;
  };
  void Note(uint32_t id, uint64_t sequence, int64_t now_us);

  std::string channel_;
  std::unique_ptr<Mac> mac_;
  std::array<Source, kMaxSources> sources_{};
  int source_count_ = 0;
  int64_t last_seen_us_ = 0;  // of the latest datagram with a trailer
  int active_ = 0;
  bool warned_ = false;
  bool warn_pending_ = false;
};

// Trailer checks for tools that subscribe with raw LCM handlers rather than bus::Subscriber
// (the launcher, the runner, the soak): one ChannelGuard per channel, made on first use. On an
// open bus everything passes.
class RawGate {
 public:
  explicit RawGate(std::optional<BusKey> key) : key_(key) {}
  // True when the datagram may be decoded; *payload_size is then the LCM message's size.
  bool Pass(const std::string& channel, const void* data, std::size_t size,
            std::size_t* payload_size, std::string* why = nullptr);
  int64_t refused() const { return refused_; }

 private:
  std::optional<BusKey> key_;
  std::map<std::string, ChannelGuard> guards_;
  int64_t refused_ = 0;
};

// `bytes` (an encoded LCM message) with the trailer of `auth`: what a node sends. For tools
// that publish as an operator (E-stop, scenario control) on a possibly keyed bus.
std::vector<uint8_t> SealedDatagram(BusAuth& auth, Mac* mac, std::string_view channel,
                                    const std::vector<uint8_t>& bytes);
template <class Msg>
std::vector<uint8_t> SealedMessage(BusAuth& auth, Mac* mac, std::string_view channel,
                                   const Msg& msg) {
  std::vector<uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
  msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return SealedDatagram(auth, mac, channel, bytes);
}

}  // namespace quadsag::bus
