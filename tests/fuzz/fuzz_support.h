#pragma once
// Shared by the libFuzzer targets: the verdict rules. A documented error
// (arapedit::InvalidInputError, arapedit::IOError) is a correct answer to hostile bytes; any
// other exception, a crash, a sanitizer report or a timeout is a bug. An input that is
// accepted must also give a result that passes the checks the rest of the program relies on
// (`oracle` failures are reported like crashes). Nothing here touches the file system.
// Thread-safety: the helpers are reentrant (libFuzzer calls them from one thread).
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

#include "geometry/errors.h"

namespace arapedit::fuzz {

/// Prints what broke and aborts, which libFuzzer reports as a crash and saves the input.
[[noreturn]] inline void bug(const std::string& what) {
  std::fprintf(stderr, "arapedit fuzz: BUG: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// Runs `body`; documented errors count as success, everything else is a bug.
template <class Body>
void run_guarded(Body&& body) {
  try {
    body();
  } catch (const InvalidInputError&) {
  } catch (const IOError&) {
  } catch (const std::exception& e) {
    bug(std::string("undocumented exception escaped: ") + e.what());
  } catch (...) {
    bug("a non-std exception escaped");
  }
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace arapedit::fuzz
