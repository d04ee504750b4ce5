#include "artisan/common/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

#include "artisan/common/error.h"

namespace artisan {
namespace {

std::filesystem::path temporaryPathFor(const std::filesystem::path& path) {
  static std::atomic<unsigned> counter{0};
  std::filesystem::path tmp = path;
  // Built by appending: GCC 12 warns falsely (-Wrestrict) on "." + std::string.
  std::string name = ".";
  name += path.filename().string();
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(counter.fetch_add(1));
  tmp.replace_filename(name);
  return tmp;
}

/// Flushes the file's data to the device (std::ofstream cannot), so that a crash after the
/// rename cannot leave an empty target.
void syncFile(const std::filesystem::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // best effort: the data was written and closed successfully
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write) {
  ARTISAN_THROW_UNLESS(!path.empty(), "cannot write a file with an empty path");
  const std::filesystem::path tmp = temporaryPathFor(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) {
        ARTISAN_THROW(path.string(), ": cannot create ", tmp.string(), ": ", std::strerror(errno));
      }
      write(out);
      out.flush();
      ARTISAN_THROW_UNLESS(out.good(), path.string(), ": write failed (disk full?)");
      out.close();
      ARTISAN_THROW_UNLESS(!out.fail(), path.string(), ": closing the file failed");
    }
    syncFile(tmp);
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    ARTISAN_THROW_UNLESS(!ec, path.string(),
                         ": cannot rename the temporary file into place: ", ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes) {
  writeFileAtomically(path, [bytes](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace artisan
