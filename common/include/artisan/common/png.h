#pragma once
/// @file
/// 8-bit PNG pictures for people (range, reflectance, label images). Written atomically
/// (artisan/common/atomic_file.h). Row-major, row 0 at the top, like OrganizedScan.

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

namespace artisan {

/// Writes a gray image: `pixels` holds width*height bytes. Throws artisan::Error on bad sizes
/// or when the file cannot be written.
void writePngGray8(const std::filesystem::path& path, int width, int height,
                   std::span<const std::uint8_t> pixels);

/// Writes a colour image: `rgb` holds width*height*3 bytes (R, G, B per pixel).
void writePngRgb8(const std::filesystem::path& path, int width, int height,
                  std::span<const std::uint8_t> rgb);

/// An 8-bit image read back from a PNG (for tests and tools).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 0;                  ///< 1 = gray, 3 = RGB
  std::vector<std::uint8_t> pixels;  ///< row-major, `channels` bytes per pixel
};

/// Reads a PNG as 8-bit gray (if the file is gray) or RGB (otherwise; alpha is dropped).
Image8 readPng8(const std::filesystem::path& path);

}  // namespace artisan
