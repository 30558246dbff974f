#pragma once
// What the subcommands check of the paths they are given before doing any work: an output must
// not replace one of the command's inputs, and formats are told by their extension in any case.
#include <cctype>
#include <filesystem>
#include <string>
#include <vector>

#include "geometry/errors.h"

namespace arapedit::cli {

/// ".OBJ" → ".obj".
inline std::string lower_case_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

/// \throw InvalidInputError when `output` is (by path, link or relative name) one of `inputs`:
/// a mesh replaced by a pose or by JSON is lost, and sessions made for it no longer open.
inline void refuse_overwriting_inputs(const std::string& command, const std::string& output,
                                      const std::vector<std::string>& inputs) {
  std::error_code ec;
  for (const auto& input : inputs)
    if (!input.empty() && std::filesystem::equivalent(output, input, ec))
      throw InvalidInputError(command + ": -o " + output + " is the input " + input + "; name another file");
}

}  // namespace arapedit::cli
