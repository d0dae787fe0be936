#include "common/crc32c.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "common/rng.h"

namespace rilo::crc32c {
namespace {

// Check values from RFC 3720 (iSCSI) appendix B.4 and the common "123456789" test.
TEST(Crc32cTest, KnownValues) {
  EXPECT_EQ(Value(std::string_view("123456789")), 0xe3069283u);
  EXPECT_EQ(Value(std::string(32, '\0')), 0x8a9136aau);
  EXPECT_EQ(Value(std::string(32, '\xff')), 0x62a8ab43u);
  std::string ascending;
  for (int i = 0; i < 32; ++i) ascending.push_back(static_cast<char>(i));
  EXPECT_EQ(Value(ascending), 0x46dd794eu);
  EXPECT_EQ(Value(std::string_view("")), 0u);
}

TEST(Crc32cTest, HardwareAndTableAgreeOnEveryLengthAndAlignment) {
  Rng rng(7);
  std::vector<char> data(300);
  for (char& c : data) c = static_cast<char>(rng.Next());
  for (size_t start = 0; start < 9; ++start) {
    for (size_t n = 0; start + n <= data.size(); n += 1 + n / 8) {
      ASSERT_EQ(Value(data.data() + start, n),
                internal::ExtendPortableForTest(0, data.data() + start, n))
          << "start " << start << " length " << n;
    }
  }
}

TEST(Crc32cTest, ExtendContinuesAValue) {
  const std::string a = "hello, ";
  const std::string b = "world";
  EXPECT_EQ(Extend(Value(a), b.data(), b.size()), Value(a + b));
}

TEST(Crc32cTest, MaskIsInvertibleAndChangesTheValue) {
  for (uint32_t crc : {0u, 1u, 0xe3069283u, 0xffffffffu}) {
    EXPECT_EQ(Unmask(Mask(crc)), crc);
    EXPECT_NE(Mask(crc), crc);
  }
  // TFRecord's definition: rotate right by 15, then add the delta.
  EXPECT_EQ(Mask(0x00008000u), 0x00000001u + kMaskDelta);
}

}  // namespace
}  // namespace rilo::crc32c
