// CRC-32C (Castagnoli, reflected polynomial 0x82F63B78), the checksum of TFRecord / tfevents framing, and the
// masking that format applies to stored CRCs. Crc32c("123456789") == 0xE3069283.
// Pure functions; safe to call from any thread.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace lcerl::io {

// CRC of data[0, n) continuing from crc (the value returned for the bytes before them; 0 to start).
uint32_t Crc32cExtend(uint32_t crc, const void* data, size_t n);
inline uint32_t Crc32c(std::string_view data) { return Crc32cExtend(0, data.data(), data.size()); }

// A CRC stored next to the data it covers is masked, so that the CRC of a string that itself contains CRCs stays
// well distributed (LevelDB's and TFRecord's convention).
constexpr uint32_t kCrcMaskDelta = 0xa282ead8u;
inline uint32_t MaskCrc(uint32_t crc) { return ((crc >> 15) | (crc << 17)) + kCrcMaskDelta; }
inline uint32_t UnmaskCrc(uint32_t masked) {
  const uint32_t rot = masked - kCrcMaskDelta;
  return (rot >> 17) | (rot << 15);
}

}  // namespace lcerl::io
