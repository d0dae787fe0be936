#include "common/checked_file.h"

#include <gtest/gtest.h>

#include <string>

#include "common/error.h"

namespace rilo {
namespace {

std::string Payload() {
  std::string p;
  for (int i = 0; i < 300; ++i) p.push_back(static_cast<char>(i * 7 + 3));
  return p;
}

TEST(CheckedFileTest, RoundTrips) {
  const std::string framed = FrameCheckedPayload(Payload());
  EXPECT_EQ(framed.size(), Payload().size() + 16);
  EXPECT_EQ(UnframeCheckedPayload("f", framed), Payload());
  EXPECT_EQ(UnframeCheckedPayload("f", FrameCheckedPayload("")), "");
}

// Every flipped byte anywhere in the file is refused: none loads as data.
TEST(CheckedFileTest, EveryFlippedByteIsRefused) {
  const std::string framed = FrameCheckedPayload(Payload());
  for (size_t i = 0; i < framed.size(); ++i) {
    std::string bad = framed;
    bad[i] = static_cast<char>(bad[i] ^ 0x20);
    EXPECT_THROW(UnframeCheckedPayload("f", bad), InputError) << "byte " << i;
  }
}

TEST(CheckedFileTest, CutAndPaddedFilesAreRefusedWithTheirSizes) {
  const std::string framed = FrameCheckedPayload(Payload());
  for (const size_t size : {size_t{0}, size_t{5}, size_t{12}, framed.size() - 1}) {
    EXPECT_THROW(UnframeCheckedPayload("f", framed.substr(0, size)), InputError) << size;
  }
  try {
    UnframeCheckedPayload("ckpt.pt", framed + "x");
    FAIL() << "padding accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ckpt.pt is cut or padded: 317 bytes"), std::string::npos)
        << e.what();
  }
}

TEST(CheckedFileTest, UnframedFilesOnlyInTheFormatTheCallerNames) {
  const std::string old = "PK\x03\x04 an old zip checkpoint";
  EXPECT_THROW(UnframeCheckedPayload("f", old), InputError);
  auto zip = [](std::string_view b) { return b.substr(0, 4) == std::string_view("PK\x03\x04", 4); };
  EXPECT_EQ(UnframeCheckedPayload("f", old, zip), old);
  EXPECT_THROW(UnframeCheckedPayload("f", "garbage that is no zip", zip), InputError);
}

}  // namespace
}  // namespace rilo
