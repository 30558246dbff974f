#pragma once
// Reading an input file whole: meshes, constraints files, sessions, .sel/.def selections and
// .dmat matrices. Only regular files are
// read: a FIFO named as an input would block the open (or wait for a writer for ever), and a
// device such as /dev/zero would fill the memory.
// Thread-safety: reentrant.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace arapedit {

/// The file's bytes. \throw IOError "<path>: no such file", "<path>: is a directory",
/// "<path>: a FIFO, not a file: only regular files are read" (a device, a socket alike),
/// "<path>: too large to read into memory (...)", or "<path>: <what failed>: <strerror>".
std::string read_regular_file(const std::filesystem::path& path);

/// The same, but `check_start` sees the file's first bytes (up to 64 KiB) before the rest is
/// read and may throw: a 5 GB file of binary junk named as a text input is refused at once,
/// not after reading it whole (38 s and 5.3 GB for an OBJ in a review).
std::string read_regular_file(const std::filesystem::path& path,
                              const std::function<void(std::string_view first_bytes)>& check_start);

/// Text formats here have no NUL byte: their readers call this on the whole text, and on its
/// first bytes from check_start, so both refuse junk with the same message.
/// \throw InvalidInputError "<name>:<line>: NUL byte: this is binary data, not <what>" for the
/// first NUL byte of `text`.
void refuse_nul_bytes(std::string_view text, const std::string& name, const std::string& what);

/// "a FIFO", "a device", "a socket" or "a special file", for a stat mode that is neither a
/// regular file nor a directory (inputs and outputs name what is in the way).
std::string special_file_kind(unsigned mode);

}  // namespace arapedit
