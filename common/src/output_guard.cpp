#include "artisan/common/output_guard.h"

#include <system_error>

namespace artisan {

namespace {

std::set<std::filesystem::path> entriesUnder(const std::filesystem::path& dir) {
  std::set<std::filesystem::path> entries;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    entries.insert(it->path());
  }
  return entries;
}

}  // namespace

void OutputGuard::file(const std::filesystem::path& path) {
  std::error_code ec;
  files_.push_back({path, std::filesystem::exists(path, ec), {}});
}

void OutputGuard::directory(const std::filesystem::path& dir) {
  std::error_code ec;
  Watched watched{dir, std::filesystem::exists(dir, ec), {}};
  if (watched.existed) watched.entries_before = entriesUnder(dir);
  directories_.push_back(std::move(watched));
}

OutputGuard::~OutputGuard() {
  if (committed_) return;
  std::error_code ec;  // best effort: a destructor must not throw
  for (const Watched& f : files_) {
    if (!f.existed) std::filesystem::remove(f.path, ec);
  }
  for (auto d = directories_.rbegin(); d != directories_.rend(); ++d) {
    if (!d->existed) {
      std::filesystem::remove_all(d->path, ec);
      continue;
    }
    // Deepest first, so that a new directory is empty by the time it is removed.
    const std::set<std::filesystem::path> now = entriesUnder(d->path);
    for (auto it = now.rbegin(); it != now.rend(); ++it) {
      if (d->entries_before.count(*it) == 0) std::filesystem::remove_all(*it, ec);
    }
  }
}

}  // namespace artisan
