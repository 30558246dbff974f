// libFuzzer target: parse_session (the session JSON reader) on arbitrary bytes. An accepted
// session must pass validate_session, serialise, and parse back to the same bytes on the next
// serialisation (save -> load -> save is byte-identical, which the editor's "unsaved" flag and
// the autosave rely on). The session folder is a made-up path: nothing is opened or written.
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "session/session.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace arapedit;
  const std::filesystem::path dir = "/nonexistent/arapedit-fuzz";
  Session session;
  bool accepted = false;
  fuzz::run_guarded([&] {
    std::vector<std::string> warnings;
    session = parse_session(fuzz::as_text(data, size), "fuzz.session.json", dir, &warnings);
    accepted = true;
  });
  if (!accepted) return 0;
  try {
    validate_session(session);
    const std::string first = session_to_json(session, dir);
    const Session again = parse_session(first, "fuzz.session.json (saved)", dir);
    const std::string second = session_to_json(again, dir);
    if (first != second) fuzz::bug("session save -> load -> save is not byte-identical");
  } catch (const std::exception& e) {
    fuzz::bug(std::string("an accepted session does not survive save -> load: ") + e.what());
  }
  return 0;
}
