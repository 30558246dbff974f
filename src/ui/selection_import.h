#pragma once
// Importing a selection file into an open document: the Botsch & Sorkine benchmark's .sel
// (with the .def of the same name beside it, when there is one) or libigl's .dmat, read by the
// session importers (session/sel_def_import.h, session/dmat_import.h) for the document's mesh.
// The file's groups replace the document's (one undo step in the editor): a vertex is in one
// group at most, so merging two group sets would have to drop vertices from one of them.
// Errors: the importers' IOError / InvalidInputError, naming the file and line.
// Thread-safety: reentrant.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "session/session.h"
#include "ui/editor_document.h"

namespace arapedit::ui {

/// True for the paths imported as selections (".sel", ".dmat", any case).
[[nodiscard]] bool is_selection_path(const std::filesystem::path& path);

struct ImportedSelection {
  std::vector<HandleGroup> groups;               ///< empty groups left out (see warnings)
  std::optional<std::filesystem::path> def_file;  ///< the .def applied to a .sel's handle
  std::vector<std::string> warnings;
};

/// Reads `file` for the document's rest mesh (vertex count checked by the importer).
/// \throw IOError, InvalidInputError naming the file (and line), as the importers do.
ImportedSelection read_selection_for(const EditorDocument& doc, const std::filesystem::path& file);

/// Replaces the document's groups with `groups`; nothing selected, no active group.
void replace_groups(EditorDocument& doc, std::vector<HandleGroup> groups);

}  // namespace arapedit::ui
