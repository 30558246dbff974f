#pragma once
// Checks for the subcommands' numeric options, with messages a user can act on: CLI11's own
// ranges print their open end as 1.797...e308 in full and let NaN through to the solver.
// CLI11 runs a check on the option's text before converting it and prefixes the message with
// the option's name ("--threads: must be an integer in [1, 64], got 0").
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include <CLI/CLI.hpp>

namespace arapedit::cli {

/// An integer in [low, high] (high defaults to no bound but int's).
inline CLI::Validator integer_in(int low, int high = std::numeric_limits<int>::max()) {
  const std::string range = high == std::numeric_limits<int>::max() ? ">= " + std::to_string(low)
                                                                       : "in [" + std::to_string(low) + ", " +
                                                                             std::to_string(high) + "]";
  return CLI::Validator(
      [low, high, range](std::string& text) -> std::string {
        // As CLI11's own conversion: leading blanks and a sign are fine, trailing text is not.
        char* end = nullptr;
        errno = 0;
        const long long value = std::strtoll(text.c_str(), &end, 10);
        if (end == text.c_str() || *end != '\0' || errno == ERANGE || value < low || value > high)
          return "must be an integer " + range + ", got '" + text + "'";
        return {};
      },
      "INT " + range);
}

/// A finite number ≥ low (or > low with `strictly`).
inline CLI::Validator finite_number_above(double low, bool strictly) {
  char low_text[32];
  std::snprintf(low_text, sizeof low_text, "%g", low);
  const std::string bound = (strictly ? "> " : ">= ") + std::string(low_text);
  return CLI::Validator(
      [low, strictly, bound](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);  // subnormals too, unlike std::stod
        if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || (strictly ? value <= low : value < low))
          return "must be a finite number " + bound + ", got '" + text + "'";
        return {};
      },
      "FLOAT " + bound);
}

/// A finite number in (0, 1]: a fraction of something (e.g. of the bounding-box diagonal).
inline CLI::Validator fraction_in_unit_interval() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0' || !std::isfinite(value) || !(value > 0.0 && value <= 1.0))
          return "must be a finite number in (0, 1], got '" + text + "'";
        return {};
      },
      "FLOAT in (0, 1]");
}

}  // namespace arapedit::cli
