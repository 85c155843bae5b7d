// SPDX-License-Identifier: MIT
// Helpers of the ray-casting front end's tests: bit fields of Verilator's
// wide ports (VlWide words, 32 bits each, least significant first) and of
// 64-bit ones, signed fields read back sign-extended.
#ifndef VRC_TESTS_RAYCAST_RC_TEST_UTIL_H_
#define VRC_TESTS_RAYCAST_RC_TEST_UTIL_H_

#include <cstdint>

namespace vrc::test {

// Writes the low `width` bits of v at bit `lsb` of the word array w.
template <class Words>
void SetField(Words& w, int lsb, int width, uint64_t v) {
  for (int b = 0; b < width; ++b) {
    const int bit = lsb + b;
    const uint32_t mask = 1u << (bit % 32);
    if ((v >> b) & 1) {
      w[bit / 32] |= mask;
    } else {
      w[bit / 32] &= ~mask;
    }
  }
}
// The `width` bits at `lsb` of w, as a signed integer when `sign`.
template <class Words>
int64_t GetField(const Words& w, int lsb, int width, bool sign) {
  uint64_t v = 0;
  for (int b = 0; b < width; ++b) {
    const int bit = lsb + b;
    v |= static_cast<uint64_t>((w[bit / 32] >> (bit % 32)) & 1) << b;
  }
  if (sign && width < 64 && ((v >> (width - 1)) & 1)) v |= ~uint64_t{0} << width;
  return static_cast<int64_t>(v);
}
// The same of a port of at most 64 bits.
inline int64_t GetField(uint64_t port, int lsb, int width, bool sign) {
  const uint32_t words[2] = {static_cast<uint32_t>(port), static_cast<uint32_t>(port >> 32)};
  return GetField(words, lsb, width, sign);
}
inline uint64_t Field64(uint64_t port, int lsb, int width) {
  return (port >> lsb) & (width >= 64 ? ~uint64_t{0} : (uint64_t{1} << width) - 1);
}
inline uint64_t Put64(uint64_t port, int lsb, int width, uint64_t v) {
  const uint64_t mask = (width >= 64 ? ~uint64_t{0} : (uint64_t{1} << width) - 1) << lsb;
  return (port & ~mask) | ((v << lsb) & mask);
}

}  // namespace vrc::test

#endif  // VRC_TESTS_RAYCAST_RC_TEST_UTIL_H_
