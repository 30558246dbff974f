#include "ui/selection_import.h"

#include <system_error>
#include <utility>

#include "geometry/file_names.h"
#include "session/dmat_import.h"
#include "session/sel_def_import.h"

namespace arapedit::ui {

bool is_selection_path(const std::filesystem::path& path) {
  const std::string ext = lower_case_extension(path);
  return ext == ".sel" || ext == ".dmat";
}

ImportedSelection read_selection_for(const EditorDocument& doc, const std::filesystem::path& file) {
  ImportedSelection out;
  Session imported;
  if (lower_case_extension(file) == ".sel") {
    // The benchmark ships the handle's motion as NAME.def beside NAME.sel.
    std::filesystem::path def = file;
    def.replace_extension(".def");
    std::error_code ec;
    if (std::filesystem::is_regular_file(def, ec)) out.def_file = def;
    imported = import_sel_def(*doc.rest, doc.session.mesh_path, file, out.def_file, &out.warnings);
  } else {
    imported = import_dmat_selection(*doc.rest, doc.session.mesh_path, file, &out.warnings);
  }
  std::string left_out;
  for (HandleGroup& g : imported.groups) {
    if (g.vertices.empty()) {
      left_out += (left_out.empty() ? "'" : ", '") + g.name + "'";
      continue;
    }
    out.groups.push_back(std::move(g));
  }
  if (!left_out.empty()) out.warnings.push_back(file.string() + ": groups without vertices are not imported: " + left_out);
  return out;
}

void replace_groups(EditorDocument& doc, std::vector<HandleGroup> groups) {
  doc.session.groups = std::move(groups);
  doc.selection.clear();
  doc.active_group = -1;
}

}  // namespace arapedit::ui
