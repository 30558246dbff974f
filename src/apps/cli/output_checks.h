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

/// Called just before a command writes its output file: when what it printed so far could not
/// be written (stdout on a full disk, a closed pipe), the command fails (status 1) before the
/// file appears, rather than after it. \throw IOError naming the file not written.
inline void check_stdout_before_writing(const std::string& output) {
  errno = 0;  // what fflush sets, not an earlier call's leftover
  if (std::fflush(stdout) != 0 || std::ferror(stdout))
    throw IOError(std::string("cannot write the standard output: ") + (errno ? std::strerror(errno) : "write error") +
                  "; " + output + " is not written");
}

}  // namespace arapedit::cli
