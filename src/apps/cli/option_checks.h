#pragma once
// Checks for the subcommands' numeric options, with messages a user can act on: CLI11's own
// ranges print their open end as 1.797...e308 in full and let NaN through to the solver.
// CLI11 runs a check on the option's text before converting it and prefixes the message with
// the option's name ("--threads: must be an integer in [1, 64], got 0").
#include <charconv>
#include <cmath>
#include <cstdio>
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
        int value = 0;
        const char* end = text.data() + text.size();
        const auto [stop, error] = std::from_chars(text.data(), end, value);
        if (error != std::errc{} || stop != end || value < low || value > high)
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
        std::size_t used = 0;
        double value = std::numeric_limits<double>::quiet_NaN();
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || !std::isfinite(value) || (strictly ? value <= low : value < low))
          return "must be a finite number " + bound + ", got '" + text + "'";
        return {};
      },
      "FLOAT " + bound);
}

}  // namespace arapedit::cli
