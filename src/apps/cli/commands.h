#pragma once
// The `arapedit` subcommands. Each add_*_command registers one CLI11 subcommand whose callback
// does the work; errors are thrown (InvalidInputError, IOError, ...) and reported by main.
#include <string>

#include <CLI/CLI.hpp>

#include "geometry/errors.h"

namespace arapedit::cli {

/// A mistake in how a command was called (options that exclude each other, a value out of its
/// range, a required combination missing), found after CLI11 parsed the line: reported like
/// CLI11's own usage errors (status 2, the command's --help named), not as a failure of the work.
class UsageError : public InvalidInputError {
 public:
  UsageError(std::string command, const std::string& message) : InvalidInputError(message), command_(std::move(command)) {}
  [[nodiscard]] const std::string& command() const { return command_; }

 private:
  std::string command_;
};

void add_deform_command(CLI::App& app);   // deform_command.cpp
void add_render_command(CLI::App& app);   // render_command.cpp
void add_session_command(CLI::App& app);  // session_command.cpp
void add_bench_command(CLI::App& app);    // bench_command.cpp

}  // namespace arapedit::cli
