#include "artisan/common/pcd_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "artisan/common/atomic_file.h"
#include "artisan/common/error.h"

namespace artisan {
namespace {

static_assert(std::endian::native == std::endian::little,
              "PCD binary data is little-endian; this reader assumes a little-endian host");

/// One FIELDS entry with its SIZE/TYPE/COUNT and its byte offset within a binary point.
struct PcdField {
  std::string name;
  int size = 4;
  char type = 'F';
  int count = 1;
  std::size_t offset = 0;       ///< bytes from the start of a point (binary) / value index (ascii)
  std::size_t value_index = 0;  ///< index of its first value in an ascii line
};

enum class DataMode { kAscii, kBinary, kBinaryCompressed };

struct PcdHeader {
  std::vector<PcdField> fields;
  std::size_t width = 0;
  std::size_t height = 1;
  std::size_t points = 0;
  bool has_points = false;
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
  DataMode mode = DataMode::kBinary;
  std::size_t point_bytes = 0;   ///< binary stride
  std::size_t point_values = 0;  ///< ascii values per point
  std::size_t data_offset = 0;   ///< first byte after the DATA line
  int data_line = 0;             ///< line number of the DATA line (1-based)
};

/// Which fields the scan needs, by index into PcdHeader::fields.
struct FieldMap {
  int x = -1, y = -1, z = -1, intensity = -1;
};

std::vector<std::string_view> splitWords(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) words.push_back(line.substr(start, i - start));
  }
  return words;
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

/// Parses a non-negative integer header value, or throws naming the keyword.
std::size_t parseCount(const std::string& file, std::string_view keyword, std::string_view word) {
  std::size_t value = 0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  ARTISAN_THROW_UNLESS(ec == std::errc() && end == word.data() + word.size(), file,
                       ": malformed header: ", keyword, " value '", word,
                       "' is not a non-negative integer");
  return value;
}

double parseHeaderDouble(const std::string& file, std::string_view keyword, std::string_view word) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  ARTISAN_THROW_UNLESS(ec == std::errc() && end == word.data() + word.size(), file,
                       ": malformed header: ", keyword, " value '", word, "' is not a number");
  return value;
}

bool validTypeSize(char type, int size) {
  switch (type) {
    case 'F':
      return size == 4 || size == 8;
    case 'I':
    case 'U':
      return size == 1 || size == 2 || size == 4 || size == 8;
    default:
      return false;
  }
}

PcdHeader parseHeader(const std::string& file, std::string_view bytes,
                      const PcdReadLimits& limits) {
  PcdHeader header;
  std::vector<std::string_view> names, sizes, types, counts;
  bool have_width = false, have_height = false, have_data = false;
  std::size_t pos = 0;
  int line_number = 0;
  while (!have_data) {
    ARTISAN_THROW_UNLESS(pos < bytes.size(), file,
                         ": malformed header: no DATA line (is this a PCD file?)");
    std::size_t eol = bytes.find('\n', pos);
    ARTISAN_THROW_UNLESS(eol != std::string_view::npos && eol < limits.max_header_bytes, file,
                         ": malformed header: no DATA line within the first ",
                         std::min(bytes.size(), limits.max_header_bytes), " bytes");
    std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const auto words = splitWords(line);
    if (words.empty() || words.front().front() == '#') continue;
    const std::string key = upper(words.front());
    const std::vector<std::string_view> values(words.begin() + 1, words.end());
    const auto need_one = [&] {
      ARTISAN_THROW_UNLESS(values.size() == 1, file, ": malformed header: line ", line_number, ": ",
                           key, " takes one value, got ", values.size());
    };
    if (key == "VERSION") {
      need_one();
      const std::string_view v = values[0];
      ARTISAN_THROW_UNLESS(
          v == "0.7" || v == ".7" || v == "0.6" || v == ".6" || v == "0.5" || v == ".5", file,
          ": unsupported PCD VERSION ", v, " (expected 0.7)");
    } else if (key == "FIELDS" || key == "COLUMNS") {
      names = values;
    } else if (key == "SIZE") {
      sizes = values;
    } else if (key == "TYPE") {
      types = values;
    } else if (key == "COUNT") {
      counts = values;
    } else if (key == "WIDTH") {
      need_one();
      header.width = parseCount(file, key, values[0]);
      have_width = true;
    } else if (key == "HEIGHT") {
      need_one();
      header.height = parseCount(file, key, values[0]);
      have_height = true;
    } else if (key == "POINTS") {
      need_one();
      header.points = parseCount(file, key, values[0]);
      header.has_points = true;
    } else if (key == "VIEWPOINT") {
      ARTISAN_THROW_UNLESS(values.size() == 7, file,
                           ": malformed header: VIEWPOINT takes 7 values (tx ty tz qw qx qy qz), "
                           "got ",
                           values.size());
      std::array<double, 7> v{};
      for (int i = 0; i < 7; ++i) v[i] = parseHeaderDouble(file, key, values[i]);
      for (double value : v) {
        ARTISAN_THROW_UNLESS(std::isfinite(value), file,
                             ": malformed header: VIEWPOINT has a non-finite value");
      }
      Eigen::Quaterniond q_FS(v[3], v[4], v[5], v[6]);
      // Scaled by the largest component first: (1e300, 0, 0, 0) is a valid unnormalised
      // quaternion whose plain norm overflows to inf (and would normalise to zero).
      const double largest = q_FS.coeffs().cwiseAbs().maxCoeff();
      if (largest > 0.0) q_FS.coeffs() /= largest;
      const double norm = largest > 0.0 ? q_FS.norm() * largest : 0.0;
      ARTISAN_THROW_UNLESS(norm > 1e-9, file,
                           ": malformed header: VIEWPOINT quaternion (qw qx qy qz) = (", v[3], " ",
                           v[4], " ", v[5], " ", v[6], ") has zero length");
      q_FS.normalize();
      header.X_FS = Eigen::Isometry3d::Identity();
      header.X_FS.linear() = q_FS.toRotationMatrix();
      header.X_FS.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
    } else if (key == "DATA") {
      need_one();
      const std::string mode(values[0]);
      if (mode == "ascii") {
        header.mode = DataMode::kAscii;
      } else if (mode == "binary") {
        header.mode = DataMode::kBinary;
      } else if (mode == "binary_compressed") {
        header.mode = DataMode::kBinaryCompressed;
      } else {
        ARTISAN_THROW(file, ": unsupported DATA '", mode,
                      "' (expected ascii, binary or binary_compressed)");
      }
      have_data = true;
      header.data_line = line_number;
    } else {
      ARTISAN_THROW(file, ": malformed header: line ", line_number, ": unknown keyword '",
                    words.front(), "'");
    }
  }
  header.data_offset = pos;

  // Fields.
  ARTISAN_THROW_UNLESS(!names.empty(), file, ": malformed header: no FIELDS line");
  ARTISAN_THROW_UNLESS(!sizes.empty(), file, ": malformed header: no SIZE line");
  ARTISAN_THROW_UNLESS(!types.empty(), file, ": malformed header: no TYPE line");
  ARTISAN_THROW_UNLESS(sizes.size() == names.size(), file, ": malformed header: SIZE has ",
                       sizes.size(), " entries but FIELDS has ", names.size());
  ARTISAN_THROW_UNLESS(types.size() == names.size(), file, ": malformed header: TYPE has ",
                       types.size(), " entries but FIELDS has ", names.size());
  ARTISAN_THROW_UNLESS(counts.empty() || counts.size() == names.size(), file,
                       ": malformed header: COUNT has ", counts.size(), " entries but FIELDS has ",
                       names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    PcdField field;
    field.name = std::string(names[i]);
    const std::size_t size = parseCount(file, "SIZE", sizes[i]);
    ARTISAN_THROW_UNLESS(types[i].size() == 1, file, ": unsupported TYPE '", types[i],
                         "' of field '", field.name, "' (expected F, I or U)");
    field.type = static_cast<char>(std::toupper(static_cast<unsigned char>(types[i][0])));
    ARTISAN_THROW_UNLESS(size <= 8 && validTypeSize(field.type, static_cast<int>(size)), file,
                         ": unsupported field type of '", field.name, "': TYPE ", types[i],
                         " SIZE ", sizes[i], " (F takes SIZE 4 or 8; I and U take 1, 2, 4 or 8)");
    field.size = static_cast<int>(size);
    const std::size_t count = counts.empty() ? 1 : parseCount(file, "COUNT", counts[i]);
    ARTISAN_THROW_UNLESS(count >= 1 && count <= 4096, file, ": unsupported COUNT ", counts[i],
                         " of field '", field.name, "' (expected 1..4096)");
    field.count = static_cast<int>(count);
    field.offset = header.point_bytes;
    field.value_index = header.point_values;
    header.point_bytes += size * count;
    header.point_values += count;
    header.fields.push_back(field);
  }

  // Size.
  ARTISAN_THROW_UNLESS(have_width, file, ": malformed header: no WIDTH line");
  (void)have_height;  // HEIGHT defaults to 1 (unorganized) as in PCD v0.6
  ARTISAN_THROW_UNLESS(header.width >= 1 && header.height >= 1, file,
                       ": malformed header: WIDTH and HEIGHT must be >= 1, got WIDTH ",
                       header.width, " HEIGHT ", header.height);
  const std::size_t max_int = static_cast<std::size_t>(std::numeric_limits<int>::max());
  ARTISAN_THROW_UNLESS(header.width <= max_int && header.height <= max_int &&
                           header.width <= limits.max_points / header.height,
                       file, ": absurd size: WIDTH ", header.width, " x HEIGHT ", header.height,
                       " exceeds the limit of ", limits.max_points, " points");
  const std::size_t pixels = header.width * header.height;
  // The data size (pixels x bytes per point, and twice that for the ascii size estimate) must
  // fit in size_t: a header with thousands of COUNT 4096 fields would overflow it otherwise.
  ARTISAN_THROW_UNLESS(header.point_bytes <= std::numeric_limits<std::size_t>::max() / 2 / pixels,
                       file, ": absurd size: ", pixels, " points x ", header.point_bytes,
                       " bytes per point");
  if (header.has_points) {
    ARTISAN_THROW_UNLESS(header.points == pixels, file, ": POINTS ", header.points,
                         " does not equal WIDTH*HEIGHT = ", header.width, "*", header.height, " = ",
                         pixels);
  }
  header.points = pixels;
  return header;
}

FieldMap mapFields(const std::string& file, const PcdHeader& header) {
  FieldMap map;
  for (std::size_t i = 0; i < header.fields.size(); ++i) {
    const PcdField& field = header.fields[i];
    int* slot = nullptr;
    if (field.name == "x") slot = &map.x;
    if (field.name == "y") slot = &map.y;
    if (field.name == "z") slot = &map.z;
    if (field.name == "intensity") slot = &map.intensity;
    if (slot == nullptr) continue;  // any other field is skipped
    ARTISAN_THROW_UNLESS(*slot < 0, file, ": malformed header: field '", field.name,
                         "' appears twice in FIELDS");
    ARTISAN_THROW_UNLESS(field.count == 1, file, ": unsupported field '", field.name, "': COUNT ",
                         field.count, " (expected 1)");
    if (&map.intensity != slot) {
      ARTISAN_THROW_UNLESS(field.type == 'F', file, ": unsupported field type of '", field.name,
                           "': TYPE ", field.type, " SIZE ", field.size,
                           " (x, y, z must be F 4 or F 8)");
    }
    *slot = static_cast<int>(i);
  }
  ARTISAN_THROW_UNLESS(
      map.x >= 0 && map.y >= 0 && map.z >= 0, file, ": no x y z fields (FIELDS lists ",
      [&] {
        std::string list;
        for (const auto& f : header.fields) list += (list.empty() ? "" : " ") + f.name;
        return list;
      }(),
      "): not a point cloud with positions");
  return map;
}

/// Reads one binary value as float; F4 is copied bit for bit.
float binaryValue(const char* p, const PcdField& field) {
  switch (field.type) {
    case 'F':
      if (field.size == 4) {
        float v;
        std::memcpy(&v, p, 4);
        return v;
      } else {
        double v;
        std::memcpy(&v, p, 8);
        return static_cast<float>(v);
      }
    case 'U':
      switch (field.size) {
        case 1:
          return static_cast<float>(static_cast<std::uint8_t>(*p));
        case 2: {
          std::uint16_t v;
          std::memcpy(&v, p, 2);
          return static_cast<float>(v);
        }
        case 4: {
          std::uint32_t v;
          std::memcpy(&v, p, 4);
          return static_cast<float>(v);
        }
        default: {
          std::uint64_t v;
          std::memcpy(&v, p, 8);
          return static_cast<float>(v);
        }
      }
    default:
      switch (field.size) {
        case 1:
          return static_cast<float>(static_cast<std::int8_t>(*p));
        case 2: {
          std::int16_t v;
          std::memcpy(&v, p, 2);
          return static_cast<float>(v);
        }
        case 4: {
          std::int32_t v;
          std::memcpy(&v, p, 4);
          return static_cast<float>(v);
        }
        default: {
          std::int64_t v;
          std::memcpy(&v, p, 8);
          return static_cast<float>(v);
        }
      }
  }
}

/// PCL's LZF decompressor (liblzf format). Throws on a corrupt stream.
void lzfDecompress(const std::string& file, std::string_view in, std::vector<char>& out) {
  std::size_t ip = 0, op = 0;
  const std::size_t out_len = out.size();
  const auto corrupt = [&](const char* what) {
    ARTISAN_THROW(file, ": corrupt binary_compressed data: ", what, " at compressed byte ", ip);
  };
  while (ip < in.size()) {
    const unsigned ctrl = static_cast<unsigned char>(in[ip++]);
    if (ctrl < 32) {
      const std::size_t len = ctrl + 1;
      if (ip + len > in.size()) corrupt("literal run past the end");
      if (op + len > out_len) corrupt("output longer than the header says");
      std::memcpy(out.data() + op, in.data() + ip, len);
      ip += len;
      op += len;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in.size()) corrupt("truncated back reference");
        len += static_cast<unsigned char>(in[ip++]);
      }
      if (ip >= in.size()) corrupt("truncated back reference");
      const std::size_t back = ((ctrl & 0x1fu) << 8) + static_cast<unsigned char>(in[ip++]) + 1;
      len += 2;
      if (back > op) corrupt("back reference before the start");
      if (op + len > out_len) corrupt("output longer than the header says");
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap
    }
  }
  if (op != out_len) {
    ARTISAN_THROW(file, ": corrupt binary_compressed data: decompressed to ", op,
                  " bytes, header says ", out_len);
  }
}

bool parseAsciiFloat(std::string_view word, float& value) {
  if (!word.empty() && word.front() == '+') word.remove_prefix(1);
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), value);
  if (ec == std::errc::result_out_of_range) {
    // Denormal/overflow: fall back to double parsing and round.
    double d = 0.0;
    const auto [end2, ec2] = std::from_chars(word.data(), word.data() + word.size(), d);
    if (end2 != word.data() + word.size()) return false;
    (void)ec2;
    value = static_cast<float>(d);
    return true;
  }
  return ec == std::errc() && end == word.data() + word.size();
}

void readAscii(const std::string& file, const PcdHeader& header, const FieldMap& map,
               std::string_view data, OrganizedScan& scan) {
  std::size_t pos = 0;
  int line_number = header.data_line;
  std::size_t point = 0;
  std::vector<std::string_view> words;
  const int slots[4] = {map.x, map.y, map.z, map.intensity};
  while (pos < data.size()) {
    std::size_t eol = data.find('\n', pos);
    if (eol == std::string_view::npos) eol = data.size();
    std::string_view line = data.substr(pos, eol - pos);
    pos = eol + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    words = splitWords(line);
    if (words.empty()) continue;
    ARTISAN_THROW_UNLESS(point < header.points, file, ": line ", line_number,
                         ": more data than POINTS ", header.points);
    ARTISAN_THROW_UNLESS(words.size() == header.point_values, file, ": line ", line_number,
                         ": expected ", header.point_values, " values, got ", words.size());
    float values[4] = {0, 0, 0, std::nanf("")};
    for (std::size_t f = 0; f < header.fields.size(); ++f) {
      const PcdField& field = header.fields[f];
      for (int k = 0; k < field.count; ++k) {
        const std::string_view word = words[field.value_index + k];
        float v = 0.0f;
        ARTISAN_THROW_UNLESS(parseAsciiFloat(word, v), file, ": line ", line_number,
                             ": non-numeric value '", word, "' for field '", field.name, "'");
        for (int s = 0; s < 4; ++s) {
          if (slots[s] == static_cast<int>(f)) values[s] = v;
        }
      }
    }
    scan.p_FP[point] = Eigen::Vector3f(values[0], values[1], values[2]);
    scan.intensity[point] = values[3];
    ++point;
  }
  ARTISAN_THROW_UNLESS(point == header.points, file, ": truncated data: ", point,
                       " ascii points, POINTS says ", header.points);
}

/// Reads points from `data` where value (point i, field f) is at base_f + i * stride_f.
void readBinaryLayout(const PcdHeader& header, const FieldMap& map, const char* data,
                      bool field_major, OrganizedScan& scan) {
  const auto locate = [&](int f, std::size_t i) -> const char* {
    const PcdField& field = header.fields[f];
    if (!field_major) return data + i * header.point_bytes + field.offset;
    // binary_compressed: each field's values for all points are contiguous, in field order.
    return data + field.offset * header.points + i * static_cast<std::size_t>(field.size);
  };
  const PcdField& fx = header.fields[map.x];
  const PcdField& fy = header.fields[map.y];
  const PcdField& fz = header.fields[map.z];
  for (std::size_t i = 0; i < header.points; ++i) {
    scan.p_FP[i] =
        Eigen::Vector3f(binaryValue(locate(map.x, i), fx), binaryValue(locate(map.y, i), fy),
                        binaryValue(locate(map.z, i), fz));
    if (map.intensity >= 0) {
      scan.intensity[i] = binaryValue(locate(map.intensity, i), header.fields[map.intensity]);
    }
  }
}

/// Where the PCD bytes come from: a file or memory. read(offset, bytes) returns exactly `bytes`
/// bytes starting at `offset` (callers check against size first) or throws.
struct ByteSource {
  std::size_t size = 0;
  std::function<std::string(std::size_t offset, std::size_t bytes)> read;
};

std::string readAll(const std::string& file, std::ifstream& in, std::size_t offset,
                    std::size_t bytes) {
  std::string data(bytes, '\0');
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(data.data(), static_cast<std::streamsize>(bytes));
  ARTISAN_THROW_UNLESS(static_cast<std::size_t>(in.gcount()) == bytes, file, ": read error after ",
                       in.gcount(), " of ", bytes, " data bytes");
  return data;
}

/// The largest expansion of PCL's LZF: a 3-byte back reference yields at most 264 bytes.
constexpr std::size_t kLzfMaxExpansion = 88;

void appendFloat(std::string& out, float value) {
  char buffer[32];
  if (std::isnan(value)) {
    out += "nan";
    return;
  }
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  ARTISAN_DEMAND(ec == std::errc());
  out.append(buffer, end);
}

}  // namespace

namespace {

OrganizedScan decodePcd(const std::string& file, const ByteSource& source,
                        const PcdReadLimits& limits) {
  const std::size_t head_bytes = std::min(source.size, limits.max_header_bytes);
  const std::string head = source.read(0, head_bytes);
  const PcdHeader header = parseHeader(file, head, limits);
  const FieldMap map = mapFields(file, header);
  const std::size_t available = source.size - header.data_offset;

  // Check the claimed size against the file before allocating anything for the data.
  std::string data;
  switch (header.mode) {
    case DataMode::kBinary: {
      const std::size_t needed = header.points * header.point_bytes;
      ARTISAN_THROW_UNLESS(available >= needed, file, ": truncated data: POINTS ", header.points,
                           " x ", header.point_bytes, " bytes = ", needed,
                           " bytes of binary data, but the file has only ", available);
      data = source.read(header.data_offset, needed);
      break;
    }
    case DataMode::kAscii: {
      // Every value takes at least one character and a separator.
      const std::size_t min_bytes = header.points * header.point_values * 2 - 1;
      ARTISAN_THROW_UNLESS(available >= min_bytes, file, ": truncated data: POINTS ", header.points,
                           " ascii points need at least ", min_bytes,
                           " bytes, but the file has only ", available);
      data = source.read(header.data_offset, available);
      break;
    }
    case DataMode::kBinaryCompressed: {
      ARTISAN_THROW_UNLESS(available >= 8, file,
                           ": truncated data: binary_compressed sizes missing after DATA");
      const std::string sizes = source.read(header.data_offset, 8);
      std::uint32_t compressed = 0, uncompressed = 0;
      std::memcpy(&compressed, sizes.data(), 4);
      std::memcpy(&uncompressed, sizes.data() + 4, 4);
      const std::size_t needed = header.points * header.point_bytes;
      ARTISAN_THROW_UNLESS(uncompressed == needed, file, ": binary_compressed data of ",
                           uncompressed, " bytes does not match POINTS ", header.points, " x ",
                           header.point_bytes, " bytes = ", needed);
      ARTISAN_THROW_UNLESS(available - 8 >= compressed, file,
                           ": truncated data: binary_compressed block of ", compressed,
                           " bytes, but the file has only ", available - 8);
      // A tiny file must not make us allocate gigabytes: LZF cannot expand more than 88x.
      ARTISAN_THROW_UNLESS(needed <= static_cast<std::size_t>(compressed) * kLzfMaxExpansion, file,
                           ": corrupt binary_compressed data: ", compressed,
                           " compressed bytes cannot hold ", needed, " bytes");
      data = source.read(header.data_offset + 8, compressed);
      break;
    }
  }

  OrganizedScan scan =
      OrganizedScan::empty(static_cast<int>(header.width), static_cast<int>(header.height));
  scan.X_FS = header.X_FS;
  scan.source = file;
  switch (header.mode) {
    case DataMode::kAscii:
      readAscii(file, header, map, data, scan);
      break;
    case DataMode::kBinary:
      readBinaryLayout(header, map, data.data(), /*field_major=*/false, scan);
      break;
    case DataMode::kBinaryCompressed: {
      std::vector<char> raw(header.points * header.point_bytes);
      lzfDecompress(file, data, raw);
      readBinaryLayout(header, map, raw.data(), /*field_major=*/true, scan);
      break;
    }
  }
  return scan;
}

}  // namespace

OrganizedScan readPcd(const std::filesystem::path& path, const PcdReadLimits& limits) {
  const std::string file = path.string();
  std::error_code ec;
  const std::uintmax_t file_size = std::filesystem::file_size(path, ec);
  ARTISAN_THROW_UNLESS(!ec, file, ": cannot read: ", ec.message());
  std::ifstream in(path, std::ios::binary);
  ARTISAN_THROW_UNLESS(in.good(), file, ": cannot open for reading");
  ByteSource source;
  source.size = static_cast<std::size_t>(file_size);
  source.read = [&](std::size_t offset, std::size_t bytes) {
    return readAll(file, in, offset, bytes);
  };
  return decodePcd(file, source, limits);
}

OrganizedScan readPcdFromMemory(std::string_view bytes, const std::string& source_name,
                                const PcdReadLimits& limits) {
  ByteSource source;
  source.size = bytes.size();
  source.read = [&](std::size_t offset, std::size_t count) {
    ARTISAN_DEMAND(offset <= bytes.size() && count <= bytes.size() - offset);
    return std::string(bytes.substr(offset, count));
  };
  return decodePcd(source_name, source, limits);
}

void writePcd(const std::filesystem::path& path, const OrganizedScan& scan, PcdEncoding encoding) {
  const std::string file = path.string();
  ARTISAN_THROW_UNLESS(scan.width >= 1 && scan.height >= 1, file, ": cannot write a scan of size ",
                       scan.width, "x", scan.height);
  ARTISAN_THROW_UNLESS(scan.p_FP.size() == scan.size(), file, ": scan has ", scan.p_FP.size(),
                       " points for ", scan.width, "x", scan.height, " pixels");
  ARTISAN_THROW_UNLESS(scan.intensity.empty() || scan.intensity.size() == scan.size(), file,
                       ": scan has ", scan.intensity.size(), " intensities for ", scan.size(),
                       " pixels");
  const Eigen::Vector3d t = scan.X_FS.translation();
  const Eigen::Quaterniond q(scan.X_FS.rotation());
  char viewpoint[256];
  std::snprintf(viewpoint, sizeof(viewpoint), "%.17g %.17g %.17g %.17g %.17g %.17g %.17g", t.x(),
                t.y(), t.z(), q.w(), q.x(), q.y(), q.z());
  std::string out;
  out += "# .PCD v0.7 - Point Cloud Data file format\n";
  out += "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n";
  out += "WIDTH " + std::to_string(scan.width) + "\n";
  out += "HEIGHT " + std::to_string(scan.height) + "\n";
  out += std::string("VIEWPOINT ") + viewpoint + "\n";
  out += "POINTS " + std::to_string(scan.size()) + "\n";
  const float nan = std::nanf("");
  const auto intensity = [&](std::size_t i) {
    return scan.intensity.empty() ? nan : scan.intensity[i];
  };
  if (encoding == PcdEncoding::kAscii) {
    out += "DATA ascii\n";
    out.reserve(out.size() + scan.size() * 40);
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const Eigen::Vector3f& p = scan.p_FP[i];
      appendFloat(out, p.x());
      out += ' ';
      appendFloat(out, p.y());
      out += ' ';
      appendFloat(out, p.z());
      out += ' ';
      appendFloat(out, intensity(i));
      out += '\n';
    }
  } else {
    out += "DATA binary\n";
    const std::size_t header_size = out.size();
    out.resize(header_size + scan.size() * 16);
    char* dst = out.data() + header_size;
    for (std::size_t i = 0; i < scan.size(); ++i, dst += 16) {
      const float values[4] = {scan.p_FP[i].x(), scan.p_FP[i].y(), scan.p_FP[i].z(), intensity(i)};
      std::memcpy(dst, values, 16);
    }
  }
  writeFileAtomically(path, out);
}

}  // namespace artisan
