#include "artisan/common/ply_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "artisan/common/atomic_file.h"
#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"

namespace artisan {
namespace {

enum class Format { kAscii, kBinaryLittle, kBinaryBig };

enum class Type { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<Type> parseType(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, Type>, 16> kTypes{{
      {"char", Type::kInt8},
      {"int8", Type::kInt8},
      {"uchar", Type::kUint8},
      {"uint8", Type::kUint8},
      {"short", Type::kInt16},
      {"int16", Type::kInt16},
      {"ushort", Type::kUint16},
      {"uint16", Type::kUint16},
      {"int", Type::kInt32},
      {"int32", Type::kInt32},
      {"uint", Type::kUint32},
      {"uint32", Type::kUint32},
      {"float", Type::kFloat32},
      {"float32", Type::kFloat32},
      {"double", Type::kFloat64},
      {"float64", Type::kFloat64},
  }};
  for (const auto& [n, t] : kTypes)
    if (n == name) return t;
  return std::nullopt;
}

std::size_t sizeOf(Type t) {
  switch (t) {
    case Type::kInt8:
    case Type::kUint8:
      return 1;
    case Type::kInt16:
    case Type::kUint16:
      return 2;
    case Type::kInt32:
    case Type::kUint32:
    case Type::kFloat32:
      return 4;
    case Type::kFloat64:
      return 8;
  }
  return 0;
}

bool isInteger(Type t) { return t != Type::kFloat32 && t != Type::kFloat64; }

struct Property {
  std::string name;
  Type type = Type::kFloat32;
  bool is_list = false;
  Type count_type = Type::kUint8;  ///< lists only
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

/// Reads the data section value by value, in the file's encoding.
class Body {
 public:
  Body(const std::string& file, std::string_view data, Format format)
      : file_(file), data_(data), format_(format) {}

  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }

  /// The next value of type `t`, as a double (every PLY type converts exactly).
  double next(Type t, const char* what, std::uint64_t index) {
    return format_ == Format::kAscii ? nextAscii(t, what, index) : nextBinary(t, what, index);
  }

  /// Only whitespace may follow the last element.
  void expectEnd() {
    while (pos_ < data_.size() && isSpace(data_[pos_])) ++pos_;
    ARTISAN_THROW_UNLESS(pos_ == data_.size(), file_, ": ", data_.size() - pos_,
                         " unexpected bytes after the last element (wrong element count?)");
  }

 private:
  double nextBinary(Type t, const char* what, std::uint64_t index) {
    const std::size_t n = sizeOf(t);
    ARTISAN_THROW_UNLESS(remaining() >= n, file_, ": truncated data in ", what, " ", index);
    std::array<unsigned char, 8> b{};
    std::memcpy(b.data(), data_.data() + pos_, n);
    pos_ += n;
    const bool swap =
        (format_ == Format::kBinaryBig) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(n));
    switch (t) {
      case Type::kInt8:
        return static_cast<double>(static_cast<std::int8_t>(b[0]));
      case Type::kUint8:
        return static_cast<double>(b[0]);
      case Type::kInt16: {
        std::int16_t v;
        std::memcpy(&v, b.data(), 2);
        return v;
      }
      case Type::kUint16: {
        std::uint16_t v;
        std::memcpy(&v, b.data(), 2);
        return v;
      }
      case Type::kInt32: {
        std::int32_t v;
        std::memcpy(&v, b.data(), 4);
        return v;
      }
      case Type::kUint32: {
        std::uint32_t v;
        std::memcpy(&v, b.data(), 4);
        return v;
      }
      case Type::kFloat32: {
        float v;
        std::memcpy(&v, b.data(), 4);
        return v;
      }
      case Type::kFloat64: {
        double v;
        std::memcpy(&v, b.data(), 8);
        return v;
      }
    }
    return 0.0;
  }

  double nextAscii(Type t, const char* what, std::uint64_t index) {
    while (pos_ < data_.size() && isSpace(data_[pos_])) ++pos_;
    ARTISAN_THROW_UNLESS(pos_ < data_.size(), file_, ": truncated data in ", what, " ", index);
    std::size_t end = pos_;
    while (end < data_.size() && !isSpace(data_[end])) ++end;
    const std::string_view word = data_.substr(pos_, end - pos_);
    pos_ = end;
    double value = 0.0;
    if (isInteger(t)) {
      long long v = 0;
      const auto r = std::from_chars(word.data(), word.data() + word.size(), v);
      ARTISAN_THROW_UNLESS(r.ec == std::errc() && r.ptr == word.data() + word.size(), file_, ": '",
                           word, "' is not an integer in ", what, " ", index);
      value = static_cast<double>(v);
      const bool fits = [&] {
        switch (t) {
          case Type::kInt8:
            return v >= -128 && v <= 127;
          case Type::kUint8:
            return v >= 0 && v <= 255;
          case Type::kInt16:
            return v >= -32768 && v <= 32767;
          case Type::kUint16:
            return v >= 0 && v <= 65535;
          case Type::kInt32:
            return v >= INT32_MIN && v <= INT32_MAX;
          case Type::kUint32:
            return v >= 0 && v <= static_cast<long long>(UINT32_MAX);
          default:
            return true;
        }
      }();
      ARTISAN_THROW_UNLESS(fits, file_, ": ", word, " does not fit its type in ", what, " ", index);
    } else {
      // strtod accepts "nan" and "inf" spellings as well as decimals; it needs a terminator.
      const std::string text(word);
      char* stop = nullptr;
      value = std::strtod(text.c_str(), &stop);
      ARTISAN_THROW_UNLESS(stop == text.c_str() + text.size(), file_, ": '", word,
                           "' is not a number in ", what, " ", index);
      if (t == Type::kFloat32 && std::isfinite(value)) {
        ARTISAN_THROW_UNLESS(std::abs(value) <= std::numeric_limits<float>::max(), file_, ": ",
                             word, " does not fit its type in ", what, " ", index);
        value = static_cast<float>(value);
      }
    }
    return value;
  }

  const std::string& file_;
  std::string_view data_;
  Format format_;
  std::size_t pos_ = 0;
};

}  // namespace

OrganizedScan readPlyFromMemory(std::string_view bytes, const std::string& file,
                                const PlyReadLimits& limits) {
  // --- Header.
  ARTISAN_THROW_UNLESS(bytes.substr(0, 4) == "ply\n" || bytes.substr(0, 5) == "ply\r\n", file,
                       ": not a PLY file (it must start with the line 'ply')");
  std::optional<Format> format;
  std::vector<Element> elements;
  std::size_t pos = bytes.find('\n') + 1;
  bool ended = false;
  int line_number = 1;
  while (!ended) {
    ARTISAN_THROW_UNLESS(pos < bytes.size(), file, ": the header has no end_header line");
    const std::size_t eol = bytes.find('\n', pos);
    ARTISAN_THROW_UNLESS(eol != std::string_view::npos, file,
                         ": the header has no end_header line");
    ARTISAN_THROW_UNLESS(eol < limits.max_header_bytes, file, ": header longer than ",
                         limits.max_header_bytes, " bytes");
    const std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    const std::vector<std::string_view> w = splitWords(line);
    if (w.empty()) continue;
    if (w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") {
      ended = true;
    } else if (w[0] == "format") {
      ARTISAN_THROW_UNLESS(!format, file, ": line ", line_number, ": a second format line");
      ARTISAN_THROW_UNLESS(
          w.size() == 3 && w[2] == "1.0", file, ": line ", line_number,
          ": expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
      if (w[1] == "ascii")
        format = Format::kAscii;
      else if (w[1] == "binary_little_endian")
        format = Format::kBinaryLittle;
      else if (w[1] == "binary_big_endian")
        format = Format::kBinaryBig;
      else
        ARTISAN_THROW(file, ": line ", line_number, ": unknown format '", w[1], "'");
    } else if (w[0] == "element") {
      ARTISAN_THROW_UNLESS(w.size() == 3, file, ": line ", line_number,
                           ": expected 'element <name> <count>'");
      Element e;
      e.name = std::string(w[1]);
      const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      ARTISAN_THROW_UNLESS(r.ec == std::errc() && r.ptr == w[2].data() + w[2].size(), file,
                           ": line ", line_number, ": element count '", w[2],
                           "' is not a non-negative integer");
      for (const Element& other : elements)
        ARTISAN_THROW_UNLESS(other.name != e.name, file, ": element '", e.name, "' twice");
      elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      ARTISAN_THROW_UNLESS(!elements.empty(), file, ": line ", line_number,
                           ": property before any element");
      Property p;
      if (w.size() == 5 && w[1] == "list") {
        const auto count_type = parseType(w[2]);
        const auto item_type = parseType(w[3]);
        ARTISAN_THROW_UNLESS(count_type && item_type && isInteger(*count_type), file, ": line ",
                             line_number, ": bad list property types '", w[2], " ", w[3], "'");
        p.is_list = true;
        p.count_type = *count_type;
        p.type = *item_type;
        p.name = std::string(w[4]);
      } else {
        ARTISAN_THROW_UNLESS(w.size() == 3, file, ": line ", line_number,
                             ": expected 'property <type> <name>' or 'property list <count "
                             "type> <item type> <name>'");
        const auto type = parseType(w[1]);
        ARTISAN_THROW_UNLESS(type, file, ": line ", line_number, ": unknown property type '", w[1],
                             "'");
        p.type = *type;
        p.name = std::string(w[2]);
      }
      for (const Property& other : elements.back().properties)
        ARTISAN_THROW_UNLESS(other.name != p.name, file, ": element '", elements.back().name,
                             "' has property '", p.name, "' twice");
      elements.back().properties.push_back(std::move(p));
    } else {
      ARTISAN_THROW(file, ": line ", line_number, ": unknown header keyword '", w[0], "'");
    }
  }
  ARTISAN_THROW_UNLESS(format, file, ": the header has no format line");

  // --- Which element holds the points, and where x, y, z and intensity are.
  const auto vertex = std::find_if(elements.begin(), elements.end(),
                                   [](const Element& e) { return e.name == "vertex"; });
  ARTISAN_THROW_UNLESS(vertex != elements.end(), file, ": no 'vertex' element");
  int ix = -1, iy = -1, iz = -1, ii = -1;
  for (std::size_t k = 0; k < vertex->properties.size(); ++k) {
    const Property& p = vertex->properties[k];
    int* slot = p.name == "x"   ? &ix
                : p.name == "y" ? &iy
                : p.name == "z" ? &iz
                : (p.name == "intensity" || p.name == "scalar_intensity" || p.name == "reflectance")
                    ? &ii
                    : nullptr;
    if (slot == nullptr) continue;
    ARTISAN_THROW_UNLESS(!p.is_list, file, ": vertex property '", p.name, "' is a list");
    if (*slot < 0) *slot = static_cast<int>(k);
  }
  ARTISAN_THROW_UNLESS(ix >= 0 && iy >= 0 && iz >= 0, file,
                       ": the vertex element needs properties x, y and z");
  const std::size_t max_points =
      std::min<std::size_t>(limits.max_points, std::numeric_limits<int>::max());
  ARTISAN_THROW_UNLESS(vertex->count <= max_points, file, ": absurd size: ", vertex->count,
                       " vertices (limit ", max_points, ")");

  // --- Data. Each instance of an element takes at least one byte (every type is >= 1 byte
  // in binary; every ascii value is >= 1 character plus a separator), so a count larger than
  // the bytes left is a lie, found before any allocation or long loop.
  Body body(file, bytes.substr(pos), *format);
  OrganizedScan scan;
  for (const Element& e : elements) {
    ARTISAN_THROW_UNLESS(!e.properties.empty() || e.count == 0, file, ": element '", e.name,
                         "' has no properties");
    ARTISAN_THROW_UNLESS(e.count <= body.remaining(), file, ": truncated data: element '", e.name,
                         "' claims ", e.count, " entries, only ", body.remaining(),
                         " bytes are left");
    const bool is_vertex = &e == &*vertex;
    if (is_vertex) {
      scan = OrganizedScan::empty(static_cast<int>(e.count), e.count > 0 ? 1 : 0);
    }
    std::array<double, 4> v{};
    for (std::uint64_t n = 0; n < e.count; ++n) {
      for (std::size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (p.is_list) {
          const double count = body.next(p.count_type, e.name.c_str(), n);
          ARTISAN_THROW_UNLESS(count >= 0 && count <= static_cast<double>(body.remaining()), file,
                               ": ", e.name, " ", n, ": list length ", count,
                               " is negative or longer than the data left");
          for (auto j = static_cast<std::uint64_t>(count); j > 0; --j)
            body.next(p.type, e.name.c_str(), n);
          continue;
        }
        const double value = body.next(p.type, e.name.c_str(), n);
        if (!is_vertex) continue;
        const int ik = static_cast<int>(k);
        if (ik == ix) v[0] = value;
        if (ik == iy) v[1] = value;
        if (ik == iz) v[2] = value;
        if (ik == ii) v[3] = value;
      }
      if (!is_vertex) continue;
      // Scans are float32: a finite double beyond float's range would become infinite.
      constexpr double kFloatMax = std::numeric_limits<float>::max();
      for (int c = 0; c < 4; ++c) {
        const double x = v[static_cast<std::size_t>(c)];
        ARTISAN_THROW_UNLESS(!std::isinf(x), file, ": vertex ", n, ": infinite ",
                             c < 3 ? "coordinate" : "intensity");
        ARTISAN_THROW_UNLESS(std::isnan(x) || std::abs(x) <= kFloatMax, file, ": vertex ", n,
                             ": value ", x, " is beyond float32 range");
      }
      scan.p_FP[n] = Eigen::Vector3d(v[0], v[1], v[2]).cast<float>();
      if (ii >= 0) scan.intensity[n] = static_cast<float>(v[3]);
    }
  }
  body.expectEnd();
  scan.source = file;
  return scan;
}

OrganizedScan readPly(const std::filesystem::path& path, const PlyReadLimits& limits) {
  const std::string file = path.string();
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  ARTISAN_THROW_UNLESS(!ec, file, ": cannot read: ", ec.message());
  // The most a cloud within the limits can take: ascii, a few numbers of < 64 characters each.
  const std::uintmax_t max_bytes = limits.max_header_bytes + 64ull * 16 * limits.max_points;
  ARTISAN_THROW_UNLESS(size <= max_bytes, file, ": absurd size: ", size, " bytes");
  std::ifstream in(path, std::ios::binary);
  ARTISAN_THROW_UNLESS(in.good(), file, ": cannot open for reading");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  ARTISAN_THROW_UNLESS(static_cast<std::uintmax_t>(in.gcount()) == size, file,
                       ": read error after ", in.gcount(), " of ", size, " bytes");
  return readPlyFromMemory(bytes, file, limits);
}

std::vector<Eigen::Vector3d> readCloudPoints(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  OrganizedScan scan;
  if (ext == ".ply") {
    scan = readPly(path);
  } else if (ext == ".pcd") {
    scan = readPcd(path);
  } else {
    ARTISAN_THROW(path.string(), ": unknown point cloud extension '", ext,
                  "' (expected .ply or .pcd)");
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(scan.p_FP.size());
  for (const Eigen::Vector3f& p : scan.p_FP)
    if (p.allFinite()) points.push_back(p.cast<double>());
  return points;
}

void writePly(const std::filesystem::path& path, const std::vector<Eigen::Vector3d>& p_F) {
  for (std::size_t i = 0; i < p_F.size(); ++i) {
    ARTISAN_THROW_UNLESS(p_F[i].allFinite(), path.string(), ": point ", i,
                         " is not finite; refusing to write it");
  }
  std::ostringstream header;
  header << "ply\nformat binary_little_endian 1.0\ncomment written by artisan\nelement vertex "
         << p_F.size() << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  std::string bytes = header.str();
  const std::size_t start = bytes.size();
  bytes.resize(start + 12 * p_F.size());
  for (std::size_t i = 0; i < p_F.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      float v = static_cast<float>(p_F[i][c]);
      if constexpr (std::endian::native == std::endian::big) {
        std::uint32_t u = 0;
        std::memcpy(&u, &v, 4);
        u = __builtin_bswap32(u);
        std::memcpy(&v, &u, 4);
      }
      std::memcpy(bytes.data() + start + 12 * i + 4 * static_cast<std::size_t>(c), &v, 4);
    }
  }
  writeFileAtomically(path, bytes);
}

}  // namespace artisan
