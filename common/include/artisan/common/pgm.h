#pragma once
/// @file
/// 16-bit binary PGM (P5) label images: the format of the shared real scans' label files
/// (pcd2artisan.py --labels) and of sensorsim's ground-truth label images. Row-major, row 0 at
/// the top. Written atomically.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace artisan {

/// Writes a 16-bit PGM (maxval 65535, big-endian samples as the format requires).
void writePgm16(const std::filesystem::path& path, int width, int height,
                std::span<const std::uint16_t> values);

struct Pgm16 {
  int width = 0;
  int height = 0;
  std::vector<std::uint16_t> values;
};

/// Reads an 8- or 16-bit binary PGM (P5) into 16-bit values. Throws artisan::Error naming the
/// file on a malformed or truncated file.
Pgm16 readPgm(const std::filesystem::path& path);

/// The same reader over file content in memory; `source` names it in messages.
Pgm16 readPgmFromMemory(std::string_view bytes, const std::string& source);

}  // namespace artisan
