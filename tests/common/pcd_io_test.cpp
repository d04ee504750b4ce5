#include "artisan/common/pcd_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "artisan/common/error.h"

namespace artisan {
namespace {

namespace fs = std::filesystem;

/// A fresh directory per test, removed afterwards.
class PcdIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("artisan_pcd_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path writeRaw(const std::string& name, const std::string& bytes) {
    const fs::path path = dir_ / name;
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

  fs::path dir_;
};

std::uint32_t bits(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}

/// A scan with random values, no-return pixels (NaN xyz, including a negative NaN with a
/// payload), NaN intensities and a non-trivial viewpoint.
OrganizedScan makeScan(int width, int height) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-40.0f, 40.0f);
  OrganizedScan scan = OrganizedScan::empty(width, height);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    scan.p_FP[i] = Eigen::Vector3f(value(rng), value(rng), value(rng));
    scan.intensity[i] = value(rng) * 1e-3f;
  }
  scan.p_FP[1] = Eigen::Vector3f::Constant(std::nanf(""));
  std::uint32_t payload_nan_bits = 0xFFC01234u;  // negative quiet NaN with a payload
  float payload_nan;
  std::memcpy(&payload_nan, &payload_nan_bits, 4);
  scan.p_FP[2] = Eigen::Vector3f::Constant(payload_nan);
  scan.intensity[3] = std::nanf("");
  scan.p_FP[4] = Eigen::Vector3f(1e-40f, -0.0f, 3.4e38f);  // denormal, signed zero, huge
  scan.X_FS = Eigen::Translation3d(1.5, -2.25, 0.75) *
              Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized());
  return scan;
}

void expectSamePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  constexpr double kPoseTol = 1e-15;  // 17 significant digits in the header
  EXPECT_LT((a.matrix() - b.matrix()).cwiseAbs().maxCoeff(), 4 * kPoseTol);
}

std::string expectError(const fs::path& path, const PcdReadLimits& limits = {}) {
  try {
    readPcd(path, limits);
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    EXPECT_EQ(message.rfind(path.string(), 0), 0u) << "names the file: " << message;
    return message;
  }
  ADD_FAILURE() << path << ": expected artisan::Error";
  return "";
}

TEST_F(PcdIoTest, BinaryRoundTripIsBitExact) {
  const OrganizedScan scan = makeScan(7, 5);
  writePcd(dir_ / "a.pcd", scan, PcdEncoding::kBinary);
  const OrganizedScan back = readPcd(dir_ / "a.pcd");
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  EXPECT_EQ(back.source, (dir_ / "a.pcd").string());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(bits(back.p_FP[i][k]), bits(scan.p_FP[i][k])) << "pixel " << i << " axis " << k;
    }
    EXPECT_EQ(bits(back.intensity[i]), bits(scan.intensity[i])) << "pixel " << i;
  }
  expectSamePose(back.X_FS, scan.X_FS);
  EXPECT_EQ(back.countValid(), scan.countValid());
}

TEST_F(PcdIoTest, AsciiRoundTripIsExactForNumbersAndKeepsNaN) {
  const OrganizedScan scan = makeScan(6, 4);
  writePcd(dir_ / "a.pcd", scan, PcdEncoding::kAscii);
  const OrganizedScan back = readPcd(dir_ / "a.pcd");
  ASSERT_EQ(back.size(), scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      if (std::isnan(scan.p_FP[i][k])) {
        EXPECT_TRUE(std::isnan(back.p_FP[i][k])) << "pixel " << i;
      } else {
        // Shortest round-trip decimal: the same float bit for bit, signed zero included.
        EXPECT_EQ(bits(back.p_FP[i][k]), bits(scan.p_FP[i][k])) << "pixel " << i << " " << k;
      }
    }
    if (std::isnan(scan.intensity[i])) {
      EXPECT_TRUE(std::isnan(back.intensity[i]));
    } else {
      EXPECT_EQ(bits(back.intensity[i]), bits(scan.intensity[i])) << "pixel " << i;
    }
  }
  expectSamePose(back.X_FS, scan.X_FS);
}

TEST_F(PcdIoTest, WriterReplacesAtomicallyAndLeavesNoTemporaryFiles) {
  writePcd(dir_ / "a.pcd", makeScan(3, 3));
  writePcd(dir_ / "a.pcd", makeScan(4, 2));
  EXPECT_EQ(readPcd(dir_ / "a.pcd").width, 4);
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1);
  OrganizedScan broken = makeScan(3, 3);
  broken.p_FP.pop_back();
  EXPECT_THROW(writePcd(dir_ / "b.pcd", broken), Error);
  EXPECT_FALSE(fs::exists(dir_ / "b.pcd"));
}

TEST_F(PcdIoTest, ReadsExtraFieldsDoublesAndMissingIntensity) {
  // PCL-style: normals, packed rgb, a padding field, double z, a COUNT 3 field, CRLF lines.
  std::string header =
      "# .PCD v0.7 - Point Cloud Data file format\r\n"
      "VERSION .7\r\n"
      "FIELDS normal_x x y z rgb _ histogram\r\n"
      "SIZE 4 4 4 8 4 1 2\r\n"
      "TYPE F F F F U U I\r\n"
      "COUNT 1 1 1 1 1 1 3\r\n"
      "WIDTH 2\r\nHEIGHT 1\r\n"
      "VIEWPOINT 1 2 3 2 0 0 0\r\n"  // unnormalised identity rotation
      "POINTS 2\r\n"
      "DATA binary\r\n";
  std::string data;
  for (int i = 0; i < 2; ++i) {
    const float nx = 0.5f, x = 1.0f + i, y = -2.0f;
    const double z = 0.1 * (i + 1);
    const std::uint32_t rgb = 0x00FF8040u;
    const char pad = 0;
    const std::int16_t hist[3] = {1, -2, 3};
    data.append(reinterpret_cast<const char*>(&nx), 4);
    data.append(reinterpret_cast<const char*>(&x), 4);
    data.append(reinterpret_cast<const char*>(&y), 4);
    data.append(reinterpret_cast<const char*>(&z), 8);
    data.append(reinterpret_cast<const char*>(&rgb), 4);
    data.append(&pad, 1);
    data.append(reinterpret_cast<const char*>(hist), 6);
  }
  const OrganizedScan scan = readPcd(writeRaw("extra.pcd", header + data));
  ASSERT_EQ(scan.width, 2);
  ASSERT_EQ(scan.height, 1);  // unorganized: a one-row scan
  EXPECT_EQ(scan.p_FP[1], Eigen::Vector3f(2.0f, -2.0f, static_cast<float>(0.2)));
  EXPECT_TRUE(std::isnan(scan.intensity[0]));  // no intensity field
  EXPECT_TRUE(scan.X_FS.linear().isIdentity(1e-15));
  EXPECT_EQ(scan.X_FS.translation(), Eigen::Vector3d(1, 2, 3));

  // The same in ascii, with an integer intensity field.
  const std::string ascii =
      "VERSION 0.7\nFIELDS x y z intensity normal_x\nSIZE 4 4 4 2 4\nTYPE F F F U F\n"
      "WIDTH 1\nHEIGHT 2\nPOINTS 2\nDATA ascii\n1 2 3 7 0.5\n+4e-1 nan -inf 65535 1\n";
  const OrganizedScan a = readPcd(writeRaw("extra_ascii.pcd", ascii));
  EXPECT_EQ(a.p_FP[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(a.intensity[0], 7.0f);
  EXPECT_EQ(a.p_FP[1].x(), 0.4f);
  EXPECT_TRUE(std::isnan(a.p_FP[1].y()));
  EXPECT_FALSE(a.valid(1));
  EXPECT_EQ(a.intensity[1], 65535.0f);
}

/// A minimal LZF encoder (runs of the previous byte as back references, the rest as literals):
/// enough to produce valid PCL binary_compressed streams that exercise both LZF codes.
std::string lzfCompress(const std::string& in) {
  std::string out;
  std::size_t i = 0;
  std::string literal;
  const auto flush = [&] {
    for (std::size_t k = 0; k < literal.size(); k += 32) {
      const std::size_t n = std::min<std::size_t>(32, literal.size() - k);
      out += static_cast<char>(n - 1);
      out += literal.substr(k, n);
    }
    literal.clear();
  };
  while (i < in.size()) {
    std::size_t run = 0;
    while (i > 0 && i + run < in.size() && in[i + run] == in[i - 1] && run < 264) ++run;
    if (run >= 3) {
      flush();
      const std::size_t len = run - 2;  // encoded length; offset 1 -> stored 0
      if (len < 7) {
        out += static_cast<char>(len << 5);
      } else {
        out += static_cast<char>(7 << 5);
        out += static_cast<char>(len - 7);
      }
      out += '\0';
      i += run;
    } else {
      literal += in[i++];
    }
  }
  flush();
  return out;
}

TEST_F(PcdIoTest, ReadsBinaryCompressed) {
  const OrganizedScan scan = makeScan(5, 4);
  // Field-major layout: all x, then all y, all z, all intensity; zero-filled padding field.
  std::string raw;
  for (int f = 0; f < 5; ++f) {
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const float v = f == 4 ? 0.0f : (f == 3 ? scan.intensity[i] : scan.p_FP[i][f]);
      raw.append(reinterpret_cast<const char*>(&v), 4);
    }
  }
  const std::string packed = lzfCompress(raw);
  const std::uint32_t sizes[2] = {static_cast<std::uint32_t>(packed.size()),
                                  static_cast<std::uint32_t>(raw.size())};
  const std::string header =
      "VERSION 0.7\nFIELDS x y z intensity curvature\nSIZE 4 4 4 4 4\nTYPE F F F F F\n"
      "COUNT 1 1 1 1 1\nWIDTH 5\nHEIGHT 4\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 20\n"
      "DATA binary_compressed\n";
  const OrganizedScan back = readPcd(
      writeRaw("c.pcd", header + std::string(reinterpret_cast<const char*>(sizes), 8) + packed));
  for (std::size_t i = 0; i < scan.size(); ++i) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(bits(back.p_FP[i][k]), bits(scan.p_FP[i][k]));
    EXPECT_EQ(bits(back.intensity[i]), bits(scan.intensity[i]));
  }
  // A corrupt stream is rejected.
  const std::string bad = header + std::string(reinterpret_cast<const char*>(sizes), 8) +
                          packed.substr(0, packed.size() / 2) +
                          std::string(packed.size() - packed.size() / 2, '\x1f');
  EXPECT_NE(expectError(writeRaw("bad.pcd", bad)).find("binary_compressed"), std::string::npos);
}

const char* const kGoodHeader =
    "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n"
    "WIDTH 2\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4\n";

struct RejectCase {
  const char* description;
  std::string content;
  const char* expected;  ///< a substring of the message
};

TEST_F(PcdIoTest, RejectsBadFilesWithOneLineNamingTheProblem) {
  const std::string ascii4 = "1 2 3 4\n1 2 3 4\n1 2 3 4\n1 2 3 4\n";
  const std::string g = kGoodHeader;
  const auto replace = [&](const std::string& from, const std::string& to) {
    std::string h = g;
    h.replace(h.find(from), from.size(), to);
    return h;
  };
  const RejectCase cases[] = {
      {"not a PCD file", "hello world\n", "unknown keyword 'hello'"},
      {"no DATA line", g, "no DATA line"},
      {"empty file", "", "no DATA line"},
      {"unknown keyword", "VERSION 0.7\nFOO 1\n" + g + "DATA ascii\n" + ascii4, "unknown keyword"},
      {"SIZE shorter than FIELDS", replace("SIZE 4 4 4 4", "SIZE 4 4 4") + "DATA ascii\n" + ascii4,
       "SIZE has 3 entries but FIELDS has 4"},
      {"missing FIELDS", replace("FIELDS x y z intensity\n", "") + "DATA ascii\n" + ascii4,
       "no FIELDS line"},
      {"non-integer WIDTH", replace("WIDTH 2", "WIDTH two") + "DATA ascii\n" + ascii4,
       "WIDTH value 'two'"},
      {"zero HEIGHT", replace("HEIGHT 2", "HEIGHT 0") + "DATA ascii\n", "must be >= 1"},
      {"wrong POINTS", replace("POINTS 4", "POINTS 5") + "DATA ascii\n" + ascii4,
       "POINTS 5 does not equal WIDTH*HEIGHT = 2*2 = 4"},
      {"half float", replace("SIZE 4 4 4 4", "SIZE 4 4 2 4") + "DATA ascii\n" + ascii4,
       "unsupported field type of 'z': TYPE F SIZE 2"},
      {"unknown TYPE letter", replace("TYPE F F F F", "TYPE F F F X") + "DATA ascii\n" + ascii4,
       "unsupported field type of 'intensity': TYPE X"},
      {"integer x", replace("TYPE F F F F", "TYPE I F F F") + "DATA ascii\n" + ascii4,
       "x, y, z must be F"},
      {"COUNT 2 x", replace("COUNT 1 1 1 1", "COUNT 2 1 1 1") + "DATA ascii\n" + ascii4, "COUNT 2"},
      {"no xyz",
       replace("FIELDS x y z intensity", "FIELDS a b c intensity") + "DATA ascii\n" + ascii4,
       "no x y z fields (FIELDS lists a b c intensity)"},
      {"duplicate x",
       replace("FIELDS x y z intensity", "FIELDS x y x intensity") + "DATA ascii\n" + ascii4,
       "appears twice"},
      {"zero quaternion",
       replace("VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 0 0 0 0") + "DATA ascii\n" + ascii4,
       "zero length"},
      {"nan quaternion",
       replace("VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 nan 0 0 0") + "DATA ascii\n" + ascii4,
       "non-finite"},
      {"short VIEWPOINT",
       replace("VIEWPOINT 0 0 0 1 0 0 0", "VIEWPOINT 0 0 0 1") + "DATA ascii\n" + ascii4,
       "VIEWPOINT takes 7 values"},
      {"unknown DATA", g + "DATA zip\n", "unsupported DATA 'zip'"},
      {"truncated binary", g + "DATA binary\n" + std::string(63, '\0'),
       "truncated data: POINTS 4 x 16 bytes = 64 bytes of binary data, but the file has only 63"},
      {"truncated ascii", g + "DATA ascii\n1 2 3 4\n1 2 3 4\n1 2 3 4\n", "truncated data"},
      {"ascii line short", g + "DATA ascii\n1 2 3 4\n1 2 3\n10 20 30 40\n1 2 3 4\n",
       "line 12: expected 4 values, got 3"},
      {"ascii too long", g + "DATA ascii\n" + ascii4 + "1 2 3 4\n", "more data than POINTS 4"},
      {"non-numeric ascii", g + "DATA ascii\n1 2 3 4\n1 2 abc 4\n1 2 3 4\n1 2 3 4\n",
       "line 12: non-numeric value 'abc' for field 'z'"},
      {"trailing junk in number", g + "DATA ascii\n1 2 3 4\n1 2 3x 4\n1 2 3 4\n1 2 3 4\n",
       "non-numeric value '3x'"},
      {"absurd size",
       "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000\nHEIGHT 1000000\n"
       "POINTS 1000000000000\nDATA binary\n",
       "absurd size: WIDTH 1000000 x HEIGHT 1000000 exceeds the limit of 100000000 points"},
      {"unsupported VERSION", replace("VERSION 0.7", "VERSION 2.0") + "DATA ascii\n" + ascii4,
       "unsupported PCD VERSION 2.0"},
  };
  int index = 0;
  for (const RejectCase& c : cases) {
    const fs::path path = writeRaw("case" + std::to_string(index++) + ".pcd", c.content);
    const std::string message = expectError(path);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << c.description << ": expected '" << c.expected << "' in: " << message;
  }
}

TEST_F(PcdIoTest, HugeClaimWithinLimitsIsCheckedAgainstFileSizeBeforeAllocating) {
  // 10^12 points: allowed by these limits, but the file holds 16 bytes, so it must fail fast
  // (an attempt to allocate 16 TB would throw std::bad_alloc or take the machine down).
  const fs::path path =
      writeRaw("huge.pcd",
               "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
               "WIDTH 1000000\nHEIGHT 1000000\nPOINTS 1000000000000\nDATA binary\n" +
                   std::string(16, '\0'));
  PcdReadLimits generous;
  generous.max_points = std::size_t{2'000'000'000'000};
  EXPECT_NE(expectError(path, generous).find("truncated data"), std::string::npos);
  const fs::path ascii = writeRaw("huge_ascii.pcd",
                                  "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                  "WIDTH 1000000\nHEIGHT 1000000\nDATA ascii\n1 2 3\n");
  EXPECT_NE(expectError(ascii, generous).find("truncated data"), std::string::npos);
}

TEST_F(PcdIoTest, MissingFileIsAnError) {
  const std::string message = expectError(dir_ / "none.pcd");
  EXPECT_NE(message.find("cannot read"), std::string::npos) << message;
}

TEST(PcdIoRealScan, MugScanSanityCountMatchesPclTutorial) {
  const fs::path path = fs::path(ARTISAN_SHARED_DIR) / "real-scans" / "pcl-table-mug-stereo" /
                        "table_scene_mug_stereo_textured.pcd";
  if (!fs::exists(path)) GTEST_SKIP() << path << " not present";
  const OrganizedScan scan = readPcd(path);
  EXPECT_EQ(scan.width, 640);
  EXPECT_EQ(scan.height, 480);
  EXPECT_EQ(scan.countValid(), 209280u);  // PROVENANCE.md
  std::size_t in_band = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const float z = scan.p_FP[i].z();
    if (scan.valid(i) && z >= 0.0f && z <= 1.5f) ++in_band;
  }
  // PCL tutorial: "PointCloud after filtering has: 139897 data points" (PassThrough 0..1.5 m).
  EXPECT_EQ(in_band, 139897u);
  EXPECT_TRUE(scan.X_FS.isApprox(Eigen::Isometry3d::Identity()));
}

}  // namespace
}  // namespace artisan
