#include "quadsag/bus/auth.hpp"

#include <fcntl.h>
#include <openssl/core_names.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/params.h>
#include <openssl/rand.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

namespace quadsag::bus {
namespace {

constexpr char kMagicUnsigned[kTrailerMagicBytes] = {'Q', 'S', 'A', 'G', 't', 'r', '0', '1'};
constexpr char kMagicSigned[kTrailerMagicBytes] = {'Q', 'S', 'A', 'G', 'm', 'a', 'c', '1'};

uint64_t ReadU64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return v;
}
uint32_t ReadU32(const uint8_t* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3];
}
void WriteU64(uint64_t v, uint8_t* p) {
  for (int i = 7; i >= 0; --i, v >>= 8) p[i] = static_cast<uint8_t>(v & 0xff);
}
void WriteU32(uint32_t v, uint8_t* p) {
  for (int i = 3; i >= 0; --i, v >>= 8) p[i] = static_cast<uint8_t>(v & 0xff);
}

std::string OpenSslError(const char* what) {
  const unsigned long code = ERR_get_error();
  char text[256] = {};
  if (code != 0) ERR_error_string_n(code, text, sizeof text);
  return std::string(what) + (code != 0 ? std::string(": ") + text : std::string());
}

// Constant time, so that a forger learns nothing from how fast a wrong MAC is refused.
bool SameMac(const uint8_t* a, const uint8_t* b) {
  uint8_t diff = 0;
  for (std::size_t i = 0; i < kMacBytes; ++i) diff |= static_cast<uint8_t>(a[i] ^ b[i]);
  return diff == 0;
}

std::string Hex32(uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "%08x", v);
  return text;
}

}  // namespace

Trailer ParseTrailer(const void* data, std::size_t size) {
  Trailer t;
  t.payload_size = size;
  const auto* bytes = static_cast<const uint8_t*>(data);
  if (bytes == nullptr || size < kUnsignedTrailerBytes) return t;
  const uint8_t* magic = bytes + size - kTrailerMagicBytes;
  if (std::memcmp(magic, kMagicUnsigned, kTrailerMagicBytes) == 0) {
    t.is_signed = false;
  } else if (std::memcmp(magic, kMagicSigned, kTrailerMagicBytes) == 0 &&
             size >= kSignedTrailerBytes) {
    t.is_signed = true;
  } else {
    return t;
  }
  const std::size_t trailer = t.is_signed ? kSignedTrailerBytes : kUnsignedTrailerBytes;
  const uint8_t* p = bytes + size - trailer;
  t.present = true;
  t.payload_size = size - trailer;
  t.sequence = ReadU64(p);
  t.source = ReadU32(p + 8);
  if (t.is_signed) t.mac = p + 12;
  return t;
}

bool ParseBusKey(std::string_view text, BusKey* key, std::string* error) {
  std::string digits;
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    digits.push_back(c);
  }
  if (digits.size() != 2 * key->size()) {
    *error =
        "a bus key is 64 hex digits; this one has " + std::to_string(digits.size()) + " characters";
    return false;
  }
  for (std::size_t i = 0; i < key->size(); ++i) {
    unsigned value = 0;
    for (int k = 0; k < 2; ++k) {
      const char c = digits[2 * i + static_cast<std::size_t>(k)];
      unsigned d = 0;
      if (c >= '0' && c <= '9')
        d = static_cast<unsigned>(c - '0');
      else if (c >= 'a' && c <= 'f')
        d = static_cast<unsigned>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F')
        d = static_cast<unsigned>(c - 'A' + 10);
      else {
        *error = std::string("a bus key is 64 hex digits; found '") + c + "' at position " +
                 std::to_string(2 * i + static_cast<std::size_t>(k) + 1);
        return false;
      }
      value = value * 16 + d;
    }
    (*key)[i] = static_cast<uint8_t>(value);
  }
  return true;
}

bool LoadBusKey(const std::string& path, BusKey* key, std::string* error) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) {
    *error = "bus key file '" + path + "': " + std::strerror(errno);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    *error = "bus key file '" + path + "' is not a regular file";
    return false;
  }
  if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
    *error = "bus key file '" + path + "' can be read by others (mode " +
             std::to_string((st.st_mode >> 6) & 7) + std::to_string((st.st_mode >> 3) & 7) +
             std::to_string(st.st_mode & 7) + "); chmod 600 it";
    return false;
  }
  if (st.st_size > 4096) {
    *error = "bus key file '" + path + "' has " + std::to_string(st.st_size) +
             " bytes; a key file is 64 hex digits (limit 4096 bytes)";
    return false;
  }
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  if (!in.good() && !in.eof()) {
    *error = "bus key file '" + path + "' cannot be read";
    return false;
  }
  std::string why;
  if (!ParseBusKey(text.str(), key, &why)) {
    *error = "bus key file '" + path + "': " + why;
    return false;
  }
  return true;
}

bool WriteNewBusKey(const std::string& path, std::string* error) {
  BusKey key{};
  if (RAND_bytes(key.data(), static_cast<int>(key.size())) != 1) {
    *error = OpenSslError("cannot draw a random key");
    return false;
  }
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    *error = "cannot create '" + path + "': " + std::strerror(errno) +
             (errno == EEXIST ? " (an existing key is never overwritten)" : "");
    return false;
  }
  std::string text;
  static constexpr char kHex[] = "0123456789abcdef";
  for (uint8_t b : key) {
    text.push_back(kHex[b >> 4]);
    text.push_back(kHex[b & 15]);
  }
  text.push_back('\n');
  const bool ok = write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  const bool closed = close(fd) == 0;
  if (!ok || !closed) {
    *error = "cannot write '" + path + "': " + std::strerror(errno);
    unlink(path.c_str());
    return false;
  }
  return true;
}

std::string GitCheckoutHolding(const std::string& path) {
  std::string dir = path;
  while (true) {
    const auto slash = dir.find_last_of('/');
    if (slash == std::string::npos) return "";
    dir.resize(slash);
    if (dir.empty()) return "";
    if (access((dir + "/.git").c_str(), F_OK) == 0) return dir;
  }
}

int64_t WallClockUs() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return int64_t{ts.tv_sec} * 1000000 + ts.tv_nsec / 1000;
}

uint32_t MakeSourceId(std::string_view name) {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  const std::string text = std::string(name) + "\n" + host + "\n" + std::to_string(getpid()) +
                           "\n" + std::to_string(WallClockUs());
  uint32_t h = 2166136261u;
  for (unsigned char c : text) h = (h ^ c) * 16777619u;
  return h == 0 ? 1 : h;
}

BusAuth::BusAuth(uint32_t source, std::optional<BusKey> key) : source_(source), key_(key) {}

uint64_t BusAuth::NextSequence() {
  const uint64_t wall = static_cast<uint64_t>(WallClockUs());
  uint64_t last = last_sequence_.load(std::memory_order_relaxed);
  uint64_t next = 0;
  do {
    next = wall > last ? wall : last + 1;
  } while (!last_sequence_.compare_exchange_weak(last, next, std::memory_order_relaxed));
  return next;
}

struct Mac::State {
  EVP_MAC* mac = nullptr;
  EVP_MAC_CTX* ctx = nullptr;
  bool ok = false;
  std::string error;
};

Mac::Mac(const BusKey& key) : state_(std::make_unique<State>()) {
  state_->mac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
  if (state_->mac != nullptr) state_->ctx = EVP_MAC_CTX_new(state_->mac);
  if (state_->ctx == nullptr) {
    state_->error = OpenSslError("cannot create an HMAC context");
    return;
  }
  char digest[] = "SHA256";
  OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0),
                         OSSL_PARAM_construct_end()};
  // Keyed once here; every message re-initialises with the same key (no allocation).
  state_->ok = EVP_MAC_init(state_->ctx, key.data(), key.size(), params) == 1;
  if (!state_->ok) state_->error = OpenSslError("cannot key HMAC-SHA256");
}

Mac::~Mac() {
  if (state_->ctx != nullptr) EVP_MAC_CTX_free(state_->ctx);
  if (state_->mac != nullptr) EVP_MAC_free(state_->mac);
}

bool Mac::Compute(std::string_view channel, const uint8_t* payload, std::size_t payload_size,
                  const uint8_t* sequence_and_source, uint8_t out[kMacBytes], std::string* why) {
  static constexpr uint8_t kSeparator = 0;
  std::size_t length = 0;
  const bool ok =
      state_->ok && EVP_MAC_init(state_->ctx, nullptr, 0, nullptr) == 1 &&
      EVP_MAC_update(state_->ctx, reinterpret_cast<const unsigned char*>(channel.data()),
                     channel.size()) == 1 &&
      EVP_MAC_update(state_->ctx, &kSeparator, 1) == 1 &&
      EVP_MAC_update(state_->ctx, payload, payload_size) == 1 &&
      EVP_MAC_update(state_->ctx, sequence_and_source, 12) == 1 &&
      EVP_MAC_final(state_->ctx, out, &length, kMacBytes) == 1 && length == kMacBytes;
  if (!ok && why != nullptr) *why = state_->ok ? OpenSslError("HMAC-SHA256 failed") : state_->error;
  return ok;
}

std::size_t Seal(BusAuth& auth, Mac* mac, std::string_view channel, uint8_t* buffer,
                 std::size_t payload_size, std::string* why) {
  uint8_t* p = buffer + payload_size;
  WriteU64(auth.NextSequence(), p);
  WriteU32(auth.source(), p + 8);
  if (!auth.keyed()) {
    std::memcpy(p + 12, kMagicUnsigned, kTrailerMagicBytes);
    return payload_size + kUnsignedTrailerBytes;
  }
  if (mac == nullptr || !mac->Compute(channel, buffer, payload_size, p, p + 12, why)) {
    if (mac == nullptr && why != nullptr) *why = "a keyed bus needs a MAC to sign with";
    return 0;
  }
  std::memcpy(p + 12 + kMacBytes, kMagicSigned, kTrailerMagicBytes);
  return payload_size + kSignedTrailerBytes;
}

ChannelGuard::ChannelGuard(std::string channel, const std::optional<BusKey>& key)
    : channel_(std::move(channel)) {
  if (key) mac_ = std::make_unique<Mac>(*key);
}
ChannelGuard::~ChannelGuard() = default;
ChannelGuard::ChannelGuard(ChannelGuard&&) noexcept = default;
ChannelGuard& ChannelGuard::operator=(ChannelGuard&&) noexcept = default;

ChannelGuard::Verdict ChannelGuard::Check(const uint8_t* data, std::size_t size, int64_t now_us,
                                          std::size_t* payload_size, std::string* why) {
  const Trailer t = ParseTrailer(data, size);
  *payload_size = t.payload_size;
  if (!keyed()) {
    if (t.present) Note(t.source, t.sequence, now_us);
    return Verdict::kAccept;
  }
  if (!t.present || !t.is_signed) {
    if (why != nullptr)
      *why = channel_ + ": " +
             (t.present ? "an unsigned datagram" : "a datagram without a trailer") +
             " on a keyed bus (source " + Hex32(t.source) + ")";
    return Verdict::kUnauthenticated;
  }
  uint8_t expected[kMacBytes];
  std::string mac_error;
  if (!mac_->Compute(channel_, data, t.payload_size, data + t.payload_size, expected, &mac_error) ||
      !SameMac(expected, t.mac)) {
    if (why != nullptr)
      *why =
          channel_ + ": " +
          (mac_error.empty() ? "bad MAC (a forgery, another key, or bytes changed)" : mac_error) +
          ", claimed source " + Hex32(t.source);
    return Verdict::kUnauthenticated;
  }
  const uint64_t now = static_cast<uint64_t>(now_us);
  const uint64_t distance = t.sequence > now ? t.sequence - now : now - t.sequence;
  if (distance > static_cast<uint64_t>(kFreshnessUs)) {
    if (why != nullptr)
      *why = channel_ + ": sequence " + std::to_string(t.sequence) + " of source " +
             Hex32(t.source) + " is " + std::to_string(distance / 1000) + " ms " +
             (t.sequence > now ? "ahead of" : "behind") +
             " this clock (a replay, or clocks apart by more than " +
             std::to_string(kFreshnessUs / 1000) + " ms)";
    return Verdict::kReplayed;
  }
  for (int i = 0; i < source_count_; ++i) {
    const Source& s = sources_[static_cast<std::size_t>(i)];
    if (s.id == t.source && t.sequence <= s.last_sequence) {
      if (why != nullptr)
        *why = channel_ + ": sequence " + std::to_string(t.sequence) + " of source " +
               Hex32(t.source) + " is not after its latest (" + std::to_string(s.last_sequence) +
               "): a replay";
      return Verdict::kReplayed;
    }
  }
  Note(t.source, t.sequence, now_us);
  return Verdict::kAccept;
}

void ChannelGuard::Note(uint32_t id, uint64_t sequence, int64_t now_us) {
  Source* slot = nullptr;
  for (int i = 0; i < source_count_; ++i)
    if (sources_[static_cast<std::size_t>(i)].id == id)
      slot = &sources_[static_cast<std::size_t>(i)];
  if (slot == nullptr) {
    if (source_count_ < kMaxSources) {
      slot = &sources_[static_cast<std::size_t>(source_count_++)];
    } else {
      slot = &sources_[0];  // the longest silent one makes room
      for (auto& s : sources_)
        if (s.last_seen_us < slot->last_seen_us) slot = &s;
    }
    *slot = Source{id, 0, 0};
  }
  slot->last_sequence = std::max(slot->last_sequence, sequence);
  slot->last_seen_us = now_us;
  last_seen_us_ = now_us;
  int active = 0;
  for (int i = 0; i < source_count_; ++i)
    if (now_us - sources_[static_cast<std::size_t>(i)].last_seen_us <= kActiveUs) ++active;
  if (active > 1 && active > active_) warn_pending_ = true;
  if (active <= 1) warned_ = false;
  active_ = active;
}

bool ChannelGuard::TakeSecondPublisher(std::string* why) {
  if (!warn_pending_) return false;
  warn_pending_ = false;
  if (warned_) return false;
  warned_ = true;
  if (why != nullptr) {
    *why = channel_ + ": " + std::to_string(active_) + " publishers within " +
           std::to_string(kActiveUs / 1000) + " ms (sources";
    // Only the senders heard lately; in hex and as the heartbeats' bus.source_id counter says it.
    for (int i = 0; i < source_count_; ++i) {
      const Source& s = sources_[static_cast<std::size_t>(i)];
      if (last_seen_us_ - s.last_seen_us > kActiveUs) continue;
      *why += " " + Hex32(s.id) + "=" + std::to_string(s.id);
    }
    *why +=
        "): a second sender on the bus, or a process and its restart (each heartbeat's "
        "bus.source_id says whose)";
  }
  return true;
}

bool RawGate::Pass(const std::string& channel, const void* data, std::size_t size,
                   std::size_t* payload_size, std::string* why) {
  auto it = guards_.find(channel);
  if (it == guards_.end()) it = guards_.emplace(channel, ChannelGuard(channel, key_)).first;
  if (it->second.Check(static_cast<const uint8_t*>(data), size, WallClockUs(), payload_size, why) ==
      ChannelGuard::Verdict::kAccept)
    return true;
  ++refused_;
  return false;
}

std::vector<uint8_t> SealedDatagram(BusAuth& auth, Mac* mac, std::string_view channel,
                                    const std::vector<uint8_t>& bytes) {
  std::vector<uint8_t> out(bytes.size() + kSignedTrailerBytes);
  std::copy(bytes.begin(), bytes.end(), out.begin());
  out.resize(Seal(auth, mac, channel, out.data(), bytes.size(), nullptr));
  return out;
}

}  // namespace quadsag::bus
