#pragma once
// Crash-safe file replacement: the content is written to a temporary file in the target's
// folder, flushed and fsync'ed, then renamed over the target. A crash or a full disk during
// the write leaves the previous file untouched and no half-written target. A write-protected
// file (no write permission bit, or none for this user) is not replaced.
// Thread-safety: reentrant; concurrent writes to the same path are last-rename-wins.
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string_view>

namespace arapedit {

/// Writes `bytes` to `path` atomically. \throw IOError naming the path and the OS error.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

/// Streams content through `produce` into the temporary file, then commits atomically.
/// If `produce` throws, the temporary file is removed and the exception propagates.
/// \throw IOError naming the path and the OS error.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::FILE*)>& produce);

/// What write_file_atomically(path) needs, checked before the work that produces the content (a
/// solve, a render, a benchmark): `path` is a file name, not a directory, and its folder exists
/// and lets this process create files, and an existing file there is not write-protected.
/// \throw IOError in the words write_file_atomically uses.
void check_atomic_write_target(const std::filesystem::path& path);

/// Test hook: when set, the writer fails with IOError after this many bytes of the
/// temporary file were written (simulates a full disk). 0 disables it. Not thread-safe.
void set_atomic_write_failure_after_bytes_for_testing(std::size_t bytes);

}  // namespace arapedit
