#pragma once
// Reading an input file whole: meshes, constraints files and sessions. Only regular files are
// read: a FIFO named as an input would block the open (or wait for a writer for ever), and a
// device such as /dev/zero would fill the memory.
// Thread-safety: reentrant.
#include <filesystem>
#include <string>

namespace arapedit {

/// The file's bytes. \throw IOError "<path>: no such file", "<path>: is a directory",
/// "<path>: not a regular file (...)", or "<path>: <strerror>".
std::string read_regular_file(const std::filesystem::path& path);

}  // namespace arapedit
