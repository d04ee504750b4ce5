#include "artisan/common/png.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "../test_files.h"
#include "artisan/common/error.h"

namespace artisan {
namespace {

namespace fs = std::filesystem;

TEST(Png, GrayAndRgbRoundTrip) {
  const fs::path dir = artisan::test_files::scratchDir("png", "gray_rgb");
  constexpr int kWidth = 5, kHeight = 3;
  std::vector<std::uint8_t> gray(kWidth * kHeight), rgb(kWidth * kHeight * 3);
  for (std::size_t i = 0; i < gray.size(); ++i) gray[i] = static_cast<std::uint8_t>(i * 17);
  for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>(255 - i * 5);
  writePngGray8(dir / "g.png", kWidth, kHeight, gray);
  writePngRgb8(dir / "c.png", kWidth, kHeight, rgb);
  const Image8 g = readPng8(dir / "g.png");
  EXPECT_EQ(g.width, kWidth);
  EXPECT_EQ(g.height, kHeight);
  EXPECT_EQ(g.channels, 1);
  EXPECT_EQ(g.pixels, gray);
  const Image8 c = readPng8(dir / "c.png");
  EXPECT_EQ(c.channels, 3);
  EXPECT_EQ(c.pixels, rgb);
  EXPECT_THROW(writePngGray8(dir / "bad.png", kWidth, kHeight + 1, gray), Error);
  EXPECT_FALSE(fs::exists(dir / "bad.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace artisan

#include "artisan/common/pgm.h"

namespace artisan {
namespace {

TEST(Pgm, SixteenBitRoundTripAndTruncation) {
  const std::filesystem::path dir = artisan::test_files::scratchDir("pgm", "sixteen_bit");
  const std::vector<std::uint16_t> values = {0, 1, 255, 256, 65535, 12345};
  writePgm16(dir / "l.pgm", 3, 2, values);
  const Pgm16 back = readPgm(dir / "l.pgm");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.values, values);
  std::filesystem::resize_file(dir / "l.pgm", std::filesystem::file_size(dir / "l.pgm") - 1);
  EXPECT_THROW(readPgm(dir / "l.pgm"), Error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace artisan
