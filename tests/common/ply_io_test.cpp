// PLY reader and writer: exact values from every encoding and type, and one-line errors for
// every kind of bad file.
#include "artisan/common/ply_io.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../test_files.h"
#include "artisan/common/error.h"
#include "artisan/common/pcd_io.h"

namespace artisan {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  static const fs::path dir = artisan::test_files::scratchDir("ply", "io");
  return dir / name;
}

template <typename T>
void put(std::string& out, T value, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if (big_endian == (std::endian::native == std::endian::little)) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

/// "<file>: <message...>" from the reader, as one line.
std::string errorOf(const std::string& bytes) {
  try {
    readPlyFromMemory(bytes, "cloud.ply");
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_EQ(what.rfind("cloud.ply: ", 0), 0u) << what;
    return what;
  }
  ADD_FAILURE() << "no error for:\n" << bytes;
  return "";
}

TEST(PlyRead, AsciiWithIntensityAndFacesSkipped) {
  const std::string text =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nproperty float intensity\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "1.5 -2 3.25 255 0.5\n0 0 0 0 1\nnan 1 2 7 0.25\n3 0 1 2\n";
  const OrganizedScan scan = readPlyFromMemory(text, "a.ply");
  ASSERT_EQ(scan.width, 3);
  ASSERT_EQ(scan.height, 1);
  EXPECT_EQ(scan.p_FP[0], Eigen::Vector3f(1.5f, -2.0f, 3.25f));
  EXPECT_EQ(scan.intensity[0], 0.5f);
  EXPECT_EQ(scan.intensity[1], 1.0f);
  EXPECT_TRUE(std::isnan(scan.p_FP[2].x()));  // NaN = no return, as in PCD
  EXPECT_EQ(scan.p_FP[2].y(), 1.0f);
  EXPECT_TRUE(scan.X_FS.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(PlyRead, BinaryBothEndiansEveryTypeExact) {
  for (const bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    // Faces first, vertices after: elements in any order.
    std::string b = std::string("ply\nformat ") +
                    (big ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement face 2\nproperty list uchar uint vertex_indices\n"
                    "element vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
                    "property short s\nproperty ushort intensity\nend_header\n";
    put<std::uint8_t>(b, 3, big);
    for (std::uint32_t i : {0u, 1u, 1u}) put(b, i, big);
    put<std::uint8_t>(b, 0, big);  // an empty list
    put(b, 0.125, big), put(b, -7.0, big), put(b, 1e3, big), put<std::int16_t>(b, -3, big);
    put<std::uint16_t>(b, 40000, big);
    put(b, 4.0, big), put(b, 5.0, big), put(b, 6.0, big), put<std::int16_t>(b, 1, big);
    put<std::uint16_t>(b, 2, big);
    const OrganizedScan scan = readPlyFromMemory(b, "b.ply");
    ASSERT_EQ(scan.width, 2);
    EXPECT_EQ(scan.p_FP[0], Eigen::Vector3f(0.125f, -7.0f, 1000.0f));
    EXPECT_EQ(scan.p_FP[1], Eigen::Vector3f(4.0f, 5.0f, 6.0f));
    EXPECT_EQ(scan.intensity[0], 40000.0f);
  }
}

TEST(PlyWrite, RoundTripsThroughTheReaderAndCloudPoints) {
  const std::vector<Eigen::Vector3d> points{{1, 2, 3}, {-0.5, 0.25, 40}, {1e-3, -1e3, 0}};
  const fs::path path = scratch("round.ply");
  writePly(path, points);
  const OrganizedScan scan = readPly(path);
  ASSERT_EQ(scan.width, 3);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(scan.p_FP[i], points[i].cast<float>());
  }
  const std::vector<Eigen::Vector3d> again = readCloudPoints(path);
  ASSERT_EQ(again.size(), 3u);
  EXPECT_NEAR((again[1] - points[1]).norm(), 0.0, 1e-6);
  // An empty cloud is a valid file.
  writePly(scratch("empty.ply"), {});
  EXPECT_TRUE(readCloudPoints(scratch("empty.ply")).empty());
  // Non-finite points are refused and nothing is written.
  EXPECT_THROW(writePly(scratch("nan.ply"), {{0, std::nan(""), 0}}), Error);
  EXPECT_FALSE(fs::exists(scratch("nan.ply")));
}

TEST(PlyRead, CloudPointsDispatchesOnTheExtensionAndDropsNoReturns) {
  OrganizedScan scan = OrganizedScan::empty(2, 2);
  scan.p_FP[3] = Eigen::Vector3f(1, 2, 3);
  writePcd(scratch("s.pcd"), scan);
  const auto points = readCloudPoints(scratch("s.pcd"));
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0], Eigen::Vector3d(1, 2, 3));
  std::ofstream(scratch("s.xyz")) << "1 2 3\n";
  try {
    readCloudPoints(scratch("s.xyz"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown point cloud extension"), std::string::npos);
  }
  EXPECT_THROW(readCloudPoints(scratch("missing.ply")), Error);
}

TEST(PlyRead, BadFilesGiveOneLineNamingTheProblem) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  struct Case {
    const char* what;
    std::string bytes;
    const char* message;
  };
  const Case cases[] = {
      {"empty file", "", "not a PLY file"},
      {"not ply", "PCD\n", "not a PLY file"},
      {"no end_header", "ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header"},
      {"no format", "ply\nelement vertex 0\nproperty float x\nend_header\n", "no format line"},
      {"unknown format", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format"},
      {"bad version", "ply\nformat ascii 2.0\nend_header\n", "format"},
      {"unknown keyword", "ply\nformat ascii 1.0\nvertices 3\nend_header\n", "unknown header"},
      {"property first", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       "property before any element"},
      {"unknown type", "ply\nformat ascii 1.0\nelement vertex 1\nproperty real x\nend_header\n",
       "unknown property type"},
      {"float list count",
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list float int v\nend_header\n1 0\n",
       "bad list property types"},
      {"duplicate property",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float x\nend_header\n",
       "twice"},
      {"no xyz", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n1\n",
       "needs properties x, y and z"},
      {"no vertex", "ply\nformat ascii 1.0\nelement face 0\nproperty float q\nend_header\n",
       "no 'vertex' element"},
      {"negative count", "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n",
       "not a non-negative integer"},
      {"10^12 vertices",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n",
       "absurd size"},
      {"count past the data",
       head.substr(0, 0) + "ply\nformat binary_little_endian 1.0\nelement vertex 1000\n"
                           "property float x\nproperty float y\nproperty float z\n"
                           "end_header\nabc",
       "truncated data"},
      {"truncated ascii", head + "1 2 3\n4 5\n", "truncated data in vertex 1"},
      {"truncated binary",
       "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n12345678",
       "truncated data in vertex 0"},
      {"text in a number", head + "1 2 3\n4 five 6\n", "'five' is not a number in vertex 1"},
      {"infinite", head + "1 2 3\ninf 5 6\n", "vertex 1: infinite coordinate"},
      {"beyond a float property", head + "1 2 3\n4e39 5 6\n", "does not fit its type"},
      {"beyond float (found by fuzz_ply)",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty double x\nproperty double y\n"
       "property double z\nend_header\n1e300 0 0\n",
       "beyond float32 range"},
      {"int out of range",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nproperty uchar r\nend_header\n1 2 3 300\n",
       "does not fit its type"},
      {"list too long",
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list int int v\nend_header\n2000000000 1\n",
       "list length"},
      {"trailing garbage", head + "1 2 3\n4 5 6\n7 8 9\n", "unexpected bytes after the last"},
      {"element without properties",
       "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nelement nothing 5\nend_header\n1 2 3\n",
       "has no properties"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const std::string message = errorOf(c.bytes);
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
  }
}

TEST(PlyRead, MissingFileNamesIt) {
  try {
    readPly(scratch("no-such.ply"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no-such.ply"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace artisan
