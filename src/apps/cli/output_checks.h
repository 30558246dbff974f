#pragma once
// What the subcommands check of the paths they are given before doing any work: an output must
// not replace one of the command's inputs, and formats are told by their extension in any case.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/errors.h"
#include "geometry/file_names.h"

namespace arapedit::cli {

/// \throw InvalidInputError when `output` is (by path, link or relative name) one of `inputs`:
/// a mesh replaced by a pose or by JSON is lost, and sessions made for it no longer open.
inline void refuse_overwriting_inputs(const std::string& command, const std::string& output,
                                      const std::vector<std::string>& inputs, const std::string& option = "-o") {
  std::error_code ec;
  for (const auto& input : inputs)
    if (!input.empty() && std::filesystem::equivalent(output, input, ec))
      throw InvalidInputError(command + ": " + option + " " + output + " is the input " + input + "; name another file");
}

/// Flushes stdout: "" when everything printed so far was written, else why not ("cannot write
/// the standard output: No space left on device"). The results go to stdout: a write that
/// failed there (a full disk, a closed pipe) is a failure of the command.
inline std::string stdout_write_error() {
  errno = 0;  // what fflush sets, not an earlier call's leftover
  if (std::fflush(stdout) == 0 && !std::ferror(stdout)) return {};
  return std::string("cannot write the standard output: ") + (errno ? std::strerror(errno) : "write error");
}

/// Called just before a command writes its output file, so that a lost report fails the
/// command (status 1) before the file appears, rather than after it. \throw IOError naming
/// the file not written.
inline void check_stdout_before_writing(const std::string& output) {
  if (const std::string error = stdout_write_error(); !error.empty())
    throw IOError(error + "; " + output + " is not written");
}

}  // namespace arapedit::cli
