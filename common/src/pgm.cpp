#include "artisan/common/pgm.h"

#include <cctype>
#include <charconv>
#include <fstream>
#include <iterator>
#include <limits>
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
  ARTISAN_THROW_UNLESS(!in.bad(), path.string(), ": read error");
  return readPgmFromMemory(bytes, path.string());
}

Pgm16 readPgmFromMemory(std::string_view bytes, const std::string& source) {
  std::size_t pos = 0;
  // Header: magic, width, height, maxval, separated by whitespace (and # comments), then one
  // whitespace byte.
  const auto next_token = [&]() -> std::string_view {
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
  // A header number: decimal digits only (no sign, no trailing characters), as the format says.
  const auto next_number = [&](const char* what) -> long {
    const std::string_view token = next_token();
    long value = 0;
    const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
    ARTISAN_THROW_UNLESS(!token.empty() && ec == std::errc() && end == token.data() + token.size(),
                         source, ": malformed PGM header: ", what, " '", token,
                         "' is not a number");
    return value;
  };
  ARTISAN_THROW_UNLESS(next_token() == "P5", source, ": not a binary PGM (P5)");
  const long width = next_number("width");
  const long height = next_number("height");
  const long maxval = next_number("maxval");
  constexpr long kMaxSide = std::numeric_limits<int>::max();
  ARTISAN_THROW_UNLESS(width > 0 && height > 0 && width <= kMaxSide && height <= kMaxSide &&
                           maxval > 0 && maxval <= 65535,
                       source, ": malformed PGM header: ", width, "x", height, " maxval ", maxval);
  Pgm16 pgm;
  pgm.width = static_cast<int>(width);
  pgm.height = static_cast<int>(height);
  ++pos;  // the single whitespace byte after maxval
  // Checked against the bytes present before anything is allocated (a 10-byte header may
  // claim 2^62 pixels).
  const std::size_t n = static_cast<std::size_t>(pgm.width) * static_cast<std::size_t>(pgm.height);
  const std::size_t sample_bytes = maxval < 256 ? 1 : 2;
  ARTISAN_THROW_UNLESS(pos <= bytes.size() && (bytes.size() - pos) / sample_bytes >= n, source,
                       ": truncated PGM data: ", pgm.width, "x", pgm.height, " needs ",
                       n * sample_bytes, " bytes");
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
