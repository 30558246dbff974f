#pragma once
// Reading an input file whole: meshes, constraints files, sessions, .sel/.def selections and
// .dmat matrices. Only regular files are
// read: a FIFO named as an input would block the open (or wait for a writer for ever), and a
// device such as /dev/zero would fill the memory.
// Thread-safety: reentrant.
#include <filesystem>
#include <string>

namespace arapedit {

/// The file's bytes. \throw IOError "<path>: no such file", "<path>: is a directory",
/// "<path>: a FIFO, not a file: only regular files are read" (a device, a socket alike),
/// "<path>: too large to read into memory (...)", or "<path>: <what failed>: <strerror>".
std::string read_regular_file(const std::filesystem::path& path);

/// "a FIFO", "a device", "a socket" or "a special file", for a stat mode that is neither a
/// regular file nor a directory (inputs and outputs name what is in the way).
std::string special_file_kind(unsigned mode);

}  // namespace arapedit
