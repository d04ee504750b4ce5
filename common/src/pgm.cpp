#include "artisan/common/pgm.h"

#include <cctype>
#include <fstream>
#include <iterator>
#include <string>

#include "artisan/common/atomic_file.h"
#include "artisan/common/error.h"

namespace artisan {

void writePgm16(const std::filesystem::path& path, int width, int height,
                std::span<const std::uint16_t> values) {
  ARTISAN_THROW_UNLESS(width > 0 && height > 0, path.string(), ": PGM size must be positive, got ",
                       width, "x", height);
  const std::size_t n = static_cast<std::size_t>(width) * height;
  ARTISAN_THROW_UNLESS(values.size() == n, path.string(), ": PGM buffer holds ", values.size(),
                       " values, expected ", n);
  std::string bytes = "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n65535\n";
  bytes.reserve(bytes.size() + 2 * n);
  for (const std::uint16_t v : values) {
    bytes += static_cast<char>(v >> 8);
    bytes += static_cast<char>(v & 0xFF);
  }
  writeFileAtomically(path, bytes);
}

Pgm16 readPgm(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  ARTISAN_THROW_UNLESS(in.good(), path.string(), ": cannot open PGM for reading");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  // Header: magic, width, height, maxval, separated by whitespace (and # comments), then one
  // whitespace byte.
  const auto next_token = [&]() -> std::string {
    while (pos < bytes.size()) {
      if (bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else if (std::isspace(static_cast<unsigned char>(bytes[pos]))) {
        ++pos;
      } else {
        break;
      }
    }
    const std::size_t start = pos;
    while (pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
    return bytes.substr(start, pos - start);
  };
  ARTISAN_THROW_UNLESS(next_token() == "P5", path.string(), ": not a binary PGM (P5)");
  Pgm16 pgm;
  long maxval = 0;
  try {
    pgm.width = std::stoi(next_token());
    pgm.height = std::stoi(next_token());
    maxval = std::stol(next_token());
  } catch (const std::exception&) {
    ARTISAN_THROW(path.string(), ": malformed PGM header");
  }
  ARTISAN_THROW_UNLESS(pgm.width > 0 && pgm.height > 0 && maxval > 0 && maxval <= 65535,
                       path.string(), ": malformed PGM header: ", pgm.width, "x", pgm.height,
                       " maxval ", maxval);
  ++pos;  // the single whitespace byte after maxval
  const std::size_t n = static_cast<std::size_t>(pgm.width) * pgm.height;
  const std::size_t sample_bytes = maxval < 256 ? 1 : 2;
  ARTISAN_THROW_UNLESS(pos <= bytes.size() && bytes.size() - pos >= n * sample_bytes, path.string(),
                       ": truncated PGM data");
  pgm.values.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto hi = static_cast<unsigned char>(bytes[pos + i * sample_bytes]);
    pgm.values[i] = sample_bytes == 1
                        ? hi
                        : static_cast<std::uint16_t>(
                              (hi << 8) | static_cast<unsigned char>(bytes[pos + 2 * i + 1]));
  }
  return pgm;
}

}  // namespace artisan
