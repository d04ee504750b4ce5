// Hostile PCD and PGM files through the public readers (common/pcd_io.h, common/pgm.h), and
// crash-safe writing (common/atomic_file.h). docs/inputs.md names these tests.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "artisan/common/atomic_file.h"
#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"
#include "artisan/common/pgm.h"
#include "hostile.h"

namespace artisan::reliability {
namespace {

std::string floats(std::initializer_list<float> values) {
  std::string bytes(values.size() * 4, '\0');
  std::memcpy(bytes.data(), values.begin(), bytes.size());
  return bytes;
}

struct BadPcd {
  const char* description;
  std::string bytes;
  const char* message;  ///< expected in what()
};

// Each malformed file gives one artisan::Error naming the file and the problem, read from disk
// and from memory alike.
TEST(HostilePcd, MalformedFilesGiveOneLineErrorsNamingTheFile) {
  const std::string xyz2 = floats({1, 2, 3, 4, 5, 6});
  const BadPcd cases[] = {
      {"empty file", "", "no DATA line"},
      {"not a PCD at all", std::string("\x89PNG\r\n\x1a\n", 8), "malformed header"},
      {"binary data truncated", pcdHeader("2", "1", "binary") + xyz2.substr(0, 20),
       "truncated data"},
      {"binary data missing", pcdHeader("4", "4", "binary"), "truncated data"},
      {"ascii data truncated", pcdHeader("2", "1", "ascii") + "1 2 3\n", "truncated data"},
      {"ascii wrong value count", pcdHeader("2", "1", "ascii") + "1 2 3\n4 5       \n",
       "expected 3"},
      {"ascii non-numeric value", pcdHeader("1", "1", "ascii") + "1 two 3\n", "non-numeric"},
      {"ascii extra points", pcdHeader("1", "1", "ascii") + "1 2 3\n4 5 6\n", "more data"},
      {"POINTS disagrees with WIDTH*HEIGHT", pcdHeader("2", "1", "binary", "3") + xyz2, "POINTS 3"},
      {"negative width", pcdHeader("-2", "1", "binary") + xyz2, "non-negative integer"},
      {"zero height", pcdHeader("2", "0", "binary") + xyz2, ">= 1"},
      {"10^12 points claimed", pcdHeader("1000000", "1000000", "binary") + xyz2, "absurd size"},
      {"2^64 width", pcdHeader("18446744073709551616", "1", "binary"), "non-negative integer"},
      {"unknown DATA mode", pcdHeader("2", "1", "zip") + xyz2, "unsupported DATA"},
      {"unknown keyword", "VERSION 0.7\nCOLOUR red\n", "unknown keyword"},
      {"unsupported version", "VERSION 2.0\n", "unsupported PCD VERSION"},
      {"no x y z", "FIELDS a b c\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       "no x y z"},
      {"x as an integer field",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE U F F\nWIDTH 1\nDATA ascii\n1 2 3\n", "x, y, z must be F"},
      {"SIZE count mismatch", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       "SIZE has 2 entries"},
      {"float of size 2", "FIELDS x y z\nSIZE 2 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       "unsupported field type"},
      {"COUNT 0", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 0 1 1\nWIDTH 1\nDATA ascii\n",
       "unsupported COUNT"},
      {"x twice", "FIELDS x x z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n",
       "appears twice"},
      {"NaN in VIEWPOINT",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nVIEWPOINT 0 0 nan 1 0 0 0\nDATA ascii\n",
       "non-finite"},
      {"zero quaternion",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nVIEWPOINT 0 0 0 0 0 0 0\nDATA ascii\n",
       "zero length"},
      {"compressed sizes missing", pcdHeader("2", "1", "binary_compressed"), "sizes missing"},
      // A 100-byte file claiming 4 GB of LZF output: refused before allocating it.
      {"compressed size bomb",
       "FIELDS x y z pad\nSIZE 4 4 4 8\nTYPE F F F F\nCOUNT 1 1 1 4096\nWIDTH 131000\n"
       "DATA binary_compressed\n" +
           std::string("\x04\x00\x00\x00\xa0\xfc\xf3\xff", 8) + "abcd",
       "cannot hold"},
      {"compressed block truncated",
       pcdHeader("2", "1", "binary_compressed") +
           std::string("\xff\x00\x00\x00\x18\x00\x00\x00", 8),
       "truncated data"},
      {"compressed stream corrupt",
       pcdHeader("2", "1", "binary_compressed") +
           std::string("\x03\x00\x00\x00\x18\x00\x00\x00\xe0\x10\x10", 11),
       "corrupt binary_compressed"},
  };
  const fs::path dir = scratchDir("bad_pcd");
  for (const BadPcd& c : cases) {
    const fs::path file = dir / "bad.pcd";
    writeBytes(file, c.bytes);
    for (const bool from_memory : {false, true}) {
      SCOPED_TRACE(std::string(c.description) + (from_memory ? " (memory)" : " (file)"));
      try {
        if (from_memory) {
          (void)readPcdFromMemory(c.bytes, file.string());
        } else {
          (void)readPcd(file);
        }
        ADD_FAILURE() << "accepted";
      } catch (const Error& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(c.message), std::string::npos) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      }
    }
  }
}

// Limits are configurable: a scan over max_points is refused before its data is read.
TEST(HostilePcd, SizeLimitIsConfigurable) {
  PcdReadLimits limits;
  limits.max_points = 3;
  const std::string ok = pcdHeader("3", "1", "ascii") + "1 2 3\n4 5 6\n7 8 9\n";
  EXPECT_EQ(readPcdFromMemory(ok, "ok.pcd", limits).size(), 3u);
  const std::string big = pcdHeader("2", "2", "ascii") + "1 2 3\n4 5 6\n7 8 9\n1 1 1\n";
  EXPECT_THROW((void)readPcdFromMemory(big, "big.pcd", limits), Error);
  limits.max_header_bytes = 16;
  EXPECT_THROW((void)readPcdFromMemory(ok, "ok.pcd", limits), Error);
}

// NaN and infinite coordinates are pixels with no return; both are kept bit for bit and never
// counted as valid points.
TEST(HostilePcd, NanAndInfinitePointsAreNoReturn) {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::nanf("");
  const std::string bytes =
      pcdHeader("4", "1", "binary") + floats({1, 2, 3, nan, nan, nan, inf, 0, 1, 1, -inf, 1});
  const OrganizedScan scan = readPcdFromMemory(bytes, "nan.pcd");
  EXPECT_EQ(scan.countValid(), 1u);
  EXPECT_TRUE(scan.valid(0));
  EXPECT_FALSE(scan.valid(1));
  EXPECT_FALSE(scan.valid(2));
  EXPECT_FALSE(scan.valid(3));
  const std::string ascii = pcdHeader("3", "1", "ascii") + "nan nan nan\ninf 1 2\n1 2 -inf\n";
  EXPECT_EQ(readPcdFromMemory(ascii, "nan.pcd").countValid(), 0u);
}

// A huge but finite quaternion is a valid rotation once normalised (its plain norm overflows).
TEST(HostilePcd, HugeViewpointQuaternionIsNormalisedNotZeroed) {
  const std::string bytes =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nVIEWPOINT 1 2 3 1e300 0 0 1e300\n"
      "DATA ascii\n1 2 3\n";
  const OrganizedScan scan = readPcdFromMemory(bytes, "q.pcd");
  const Eigen::Matrix3d R = scan.X_FS.linear();
  EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R(1, 0), 1.0, 1e-12);  // 90 degrees about z
}

TEST(HostilePcd, MissingFileIsAnError) {
  const fs::path file = scratchDir("missing_pcd") / "nope.pcd";
  try {
    (void)readPcd(file);
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

TEST(HostilePgm, MalformedFilesGiveErrorsNamingTheFile) {
  struct Case {
    const char* description;
    std::string bytes;
    const char* message;
  };
  const Case cases[] = {
      {"empty", "", "not a binary PGM"},
      {"ascii PGM", "P2\n2 2\n255\n0 0 0 0\n", "not a binary PGM"},
      {"truncated pixels", std::string("P5\n2 2\n255\n\x01\x02", 13), "truncated PGM data"},
      {"truncated header", "P5\n2", "malformed PGM header"},
      {"negative width", "P5\n-2 2\n255\n", "malformed PGM header"},
      {"trailing junk in a number", "P5\n2x 2\n255\n", "malformed PGM header"},
      {"maxval too large", "P5\n1 1\n65536\n\x00\x00", "malformed PGM header"},
      {"4 x 10^18 pixels claimed", "P5\n2147483647 2147483647\n65535\n\x00\x01",
       "truncated PGM data"},
      {"width past int", "P5\n4294967296 1\n255\n\x00", "malformed PGM header"},
  };
  const fs::path dir = scratchDir("bad_pgm");
  for (const Case& c : cases) {
    SCOPED_TRACE(c.description);
    const fs::path file = dir / "bad.pgm";
    writeBytes(file, c.bytes);
    try {
      (void)readPgm(file);
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
      EXPECT_NE(what.find(c.message), std::string::npos) << what;
    }
  }
}

// A writer that fails half-way leaves neither a partial file nor a temporary one, and the old
// content of the target is intact.
TEST(CrashSafeWrite, FailedWriteLeavesTheOldFileAndNoTemporary) {
  const fs::path dir = scratchDir("atomic");
  const fs::path target = dir / "world.json";
  writeBytes(target, "old content");
  EXPECT_THROW(writeFileAtomically(target,
                                   [](std::ostream& out) {
                                     out << "half of the new con";
                                     throw std::runtime_error("disk on fire");
                                   }),
               std::runtime_error);
  EXPECT_EQ(readBytes(target), "old content");
  EXPECT_EQ(listFiles(dir), std::vector<std::string>{"world.json"});
}

TEST(CrashSafeWrite, UnwritableTargetsAreErrorsNamingThePath) {
  const fs::path dir = scratchDir("atomic_bad");
  const OrganizedScan scan = OrganizedScan::empty(2, 2);
  for (const fs::path& target : {dir / "no-such-dir" / "scan.pcd", dir}) {
    SCOPED_TRACE(target.string());
    try {
      writePcd(target, scan);
      ADD_FAILURE() << "written";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(listFiles(dir).empty());
}

}  // namespace
}  // namespace artisan::reliability
