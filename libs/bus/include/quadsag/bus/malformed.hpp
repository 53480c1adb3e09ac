#pragma once
// Malformed versions of one encoded message, as a faulty or hostile sender would publish them
// (the hostile-input tests and `sag run --inject garbage:...` send them):
// truncated, wrong fingerprint, random garbage (with and without a valid fingerprint), and the
// message with an int32 of -5, 0, 20,000,000 or INT32_MIN written at every offset (that hits
// every string length and array count of the type) and a NaN or 1e300 double at every offset
// (every floating-point field). The same list for any type, without knowing its layout.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace quadsag::hostile {

struct Datagram {
  std::string what;
  std::vector<uint8_t> bytes;
};

template <class Msg>
std::vector<uint8_t> Encode(const Msg& m) {
  std::vector<uint8_t> out(static_cast<size_t>(m.getEncodedSize()));
  m.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

inline void PutBigEndian(std::vector<uint8_t>& b, size_t at, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i)
    b[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * (bytes - 1 - i)));
}

// `good`: an encoded valid message; `other`: an encoded message of another type.
inline std::vector<Datagram> Malformed(const std::vector<uint8_t>& good,
                                       const std::vector<uint8_t>& other, uint32_t seed = 7) {
  std::vector<Datagram> out;
  for (size_t n :
       {size_t{0}, size_t{4}, size_t{7}, size_t{8}, size_t{9}, good.size() / 2, good.size() - 1})
    if (n < good.size())
      out.push_back({"truncated to " + std::to_string(n),
                     std::vector<uint8_t>(good.begin(), good.begin() + n)});
  auto wrong_hash = good;
  wrong_hash[3] ^= 0x5A;
  out.push_back({"wrong fingerprint", wrong_hash});
  out.push_back({"a message of another type", other});
  std::mt19937 rng(seed);
  for (int i = 0; i < 32; ++i) {
    std::vector<uint8_t> garbage(1 + rng() % (good.size() + 64));
    for (auto& b : garbage) b = static_cast<uint8_t>(rng());
    out.push_back({"random garbage", garbage});
    if (garbage.size() >= 8) {
      std::memcpy(garbage.data(), good.data(), 8);
      out.push_back({"random garbage after the right fingerprint", garbage});
    }
  }
  const int32_t ints[] = {-5, 0, 20000000, std::numeric_limits<int32_t>::min()};
  for (size_t at = 8; at + 4 <= good.size(); ++at)
    for (int32_t v : ints) {
      auto b = good;
      PutBigEndian(b, at, static_cast<uint32_t>(v), 4);
      out.push_back({"int32 " + std::to_string(v) + " at offset " + std::to_string(at), b});
    }
  const double doubles[] = {std::numeric_limits<double>::quiet_NaN(), 1e300};
  for (size_t at = 8; at + 8 <= good.size(); ++at)
    for (double v : doubles) {
      auto b = good;
      uint64_t u = 0;
      std::memcpy(&u, &v, 8);
      PutBigEndian(b, at, u, 8);
      out.push_back({"double " + std::to_string(v) + " at offset " + std::to_string(at), b});
    }
  return out;
}

}  // namespace quadsag::hostile
