#include "common/io/crc32c.h"

#include <gtest/gtest.h>

#include <string>

namespace lcerl::io {
namespace {

TEST(Crc32c, StandardCheckValue) {
  // The check value of CRC-32C in every catalogue of CRC parameters.
  EXPECT_EQ(Crc32c("123456789"), 0xE3069283u);
  EXPECT_EQ(Crc32c(""), 0u);
}

TEST(Crc32c, KnownVectorsFromRfc3720) {
  // iSCSI (RFC 3720, B.4): 32 bytes of zeros and of 0xFF.
  EXPECT_EQ(Crc32c(std::string(32, '\0')), 0x8A9136AAu);
  EXPECT_EQ(Crc32c(std::string(32, '\xFF')), 0x62A8AB43u);
}

TEST(Crc32c, ExtendEqualsWhole) {
  const std::string s = "hello tensorboard";
  EXPECT_EQ(Crc32cExtend(Crc32cExtend(0, s.data(), 5), s.data() + 5, s.size() - 5), Crc32c(s));
}

TEST(Crc32c, MaskRoundTripsAndMatchesFormula) {
  for (uint32_t crc : {0u, 1u, 0xE3069283u, 0xFFFFFFFFu}) {
    EXPECT_EQ(MaskCrc(crc), ((crc >> 15) | (crc << 17)) + 0xa282ead8u);
    EXPECT_EQ(UnmaskCrc(MaskCrc(crc)), crc);
  }
}

}  // namespace
}  // namespace lcerl::io
