#pragma once
/// @file
/// Writing files so that readers never see a half-written one: the content goes to a temporary
/// file in the same directory, is flushed to disk, and is then renamed over the target (rename
/// is atomic on POSIX file systems). On any failure the temporary file is removed and the
/// target is left as it was.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace artisan {

/// Calls `write` with a binary output stream on a temporary file next to `path`, then replaces
/// `path` with it. Throws artisan::Error (naming `path`) when the file cannot be created,
/// written or renamed, or when the stream is in a failed state after `write`; exceptions thrown
/// by `write` propagate after the temporary file is removed. The parent directory must exist.
void writeFileAtomically(const std::filesystem::path& path,
                         const std::function<void(std::ostream& out)>& write);

/// Convenience overload: writes `bytes` atomically.
void writeFileAtomically(const std::filesystem::path& path, std::string_view bytes);

}  // namespace artisan
