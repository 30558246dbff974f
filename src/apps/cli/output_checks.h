#pragma once
// What the subcommands check of the paths they are given before doing any work: an output must
// not replace one of the command's inputs, and formats are told by their extension in any case.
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

}  // namespace arapedit::cli
