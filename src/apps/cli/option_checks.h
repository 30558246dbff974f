#pragma once
// Checks for the subcommands' numeric options, with messages a user can act on: CLI11's own
// ranges print their open end as 1.797...e308 in full and let NaN through to the solver.
// CLI11 runs a check on the option's text before converting it and prefixes the message with
// the option's name ("--threads: must be a decimal integer in [1, 64], got 0").
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "geometry/number_parsing.h"

namespace arapedit::cli {

/// An integer in [low, high] (high defaults to no bound but int's).
inline CLI::Validator integer_in(int low, int high = std::numeric_limits<int>::max()) {
  const std::string range = high == std::numeric_limits<int>::max() ? ">= " + std::to_string(low)
                                                                       : "in [" + std::to_string(low) + ", " +
                                                                             std::to_string(high) + "]";
  return CLI::Validator(
      [low, high, range](std::string& text) -> std::string {
        // Leading blanks and a sign are fine, trailing text is not. CLI11 converts with base 0,
        // where "010" is eight: a leading zero is refused rather than read one way here and
        // another there.
        char* end = nullptr;
        errno = 0;
        const long long value = std::strtoll(text.c_str(), &end, 10);
        const std::size_t digits = text.find_first_of("0123456789");
        const bool leading_zero = digits != std::string::npos && text[digits] == '0' && digits + 1 < text.size() &&
                                  text[digits + 1] >= '0' && text[digits + 1] <= '9';
        if (end == text.c_str() || *end != '\0' || errno == ERANGE || leading_zero || value < low || value > high) {
          // A whole number past int's range is too large (or small), not "not >= 1".
          const bool whole = end != text.c_str() && *end == '\0' && !leading_zero;
          if (whole && high == std::numeric_limits<int>::max() && (errno == ERANGE || value > high))
            return "must be a decimal integer in [" + std::to_string(low) + ", " + std::to_string(high) + "], got '" +
                   text + "'";
          return "must be a decimal integer " + range + ", got '" + text + "'";
        }
        return {};
      },
      "INT " + range);
}

/// The option's text as a number, read as the text files' numbers are (decimal only: no hex
/// floats; geometry/number_parsing.h), after any leading blanks (CLI11 passes " 2" through).
inline bool option_number(const std::string& text, double& value) {
  const std::size_t first = text.find_first_not_of(" \t");
  return first != std::string::npos &&
         parse_double(std::string_view(text).substr(first), value) == NumberStatus::ok;
}

/// A finite number in [low, high], or (low, high] with `low_open`; high defaults to no bound.
inline CLI::Validator finite_number_in(double low, bool low_open, double high = std::numeric_limits<double>::max()) {
  const bool bounded = high < std::numeric_limits<double>::max();
  const std::string range = bounded ? std::string("in ") + (low_open ? "(" : "[") + number_text(low) + ", " +
                                          number_text(high) + "]"
                                    : (low_open ? "> " : ">= ") + number_text(low);
  return CLI::Validator(
      [low, low_open, high, range](std::string& text) -> std::string {
        double value = 0.0;
        if (!option_number(text, value) || (low_open ? !(value > low) : !(value >= low)) || !(value <= high))
          return "must be a finite number " + range + ", got '" + text + "'";
        return {};
      },
      "FLOAT " + range);
}

/// A finite number ≥ low (or > low with `strictly`).
inline CLI::Validator finite_number_above(double low, bool strictly) { return finite_number_in(low, strictly); }

/// A finite number in (0, 1]: a fraction of something (e.g. of the bounding-box diagonal).
inline CLI::Validator fraction_in_unit_interval() { return finite_number_in(0.0, true, 1.0); }

}  // namespace arapedit::cli
