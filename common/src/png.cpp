#include "artisan/common/png.h"

#include <png.h>

#include <cstring>
#include <string_view>

#include "artisan/common/atomic_file.h"
#include "artisan/common/error.h"

namespace artisan {
namespace {

// libpng's simplified API (png_image_*) reports errors through image.message instead of
// longjmp, so no setjmp is needed around C++ code.
void writePng(const std::filesystem::path& path, int width, int height, int channels,
              std::span<const std::uint8_t> pixels) {
  ARTISAN_THROW_UNLESS(width > 0 && height > 0, path.string(), ": PNG size must be positive, got ",
                       width, "x", height);
  const std::size_t expected = static_cast<std::size_t>(width) * height * channels;
  ARTISAN_THROW_UNLESS(pixels.size() == expected, path.string(), ": PNG buffer holds ",
                       pixels.size(), " bytes, expected ", expected);
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = channels == 1 ? PNG_FORMAT_GRAY : PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  const png_int_32 row_stride = width * channels;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, pixels.data(), row_stride, nullptr)) {
    ARTISAN_THROW(path.string(), ": PNG encoding failed: ", image.message);
  }
  std::vector<unsigned char> buffer(size);
  if (!png_image_write_to_memory(&image, buffer.data(), &size, 0, pixels.data(), row_stride,
                                 nullptr)) {
    ARTISAN_THROW(path.string(), ": PNG encoding failed: ", image.message);
  }
  writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(buffer.data()), size));
}

}  // namespace

void writePngGray8(const std::filesystem::path& path, int width, int height,
                   std::span<const std::uint8_t> pixels) {
  writePng(path, width, height, 1, pixels);
}

void writePngRgb8(const std::filesystem::path& path, int width, int height,
                  std::span<const std::uint8_t> rgb) {
  writePng(path, width, height, 3, rgb);
}

Image8 readPng8(const std::filesystem::path& path) {
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, path.c_str())) {
    ARTISAN_THROW(path.string(), ": cannot read PNG: ", image.message);
  }
  const bool gray = (image.format & PNG_FORMAT_FLAG_COLOR) == 0;
  image.format = gray ? PNG_FORMAT_GRAY : PNG_FORMAT_RGB;
  Image8 result;
  result.width = static_cast<int>(image.width);
  result.height = static_cast<int>(image.height);
  result.channels = gray ? 1 : 3;
  result.pixels.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, result.pixels.data(), 0, nullptr)) {
    png_image_free(&image);
    ARTISAN_THROW(path.string(), ": cannot decode PNG: ", image.message);
  }
  return result;
}

}  // namespace artisan
