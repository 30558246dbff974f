#include "geometry/obj_io.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <climits>
#include <cstring>
#include <istream>
#include <streambuf>

#include "geometry/mesh_io_common.h"

namespace arapedit::mesh_io_detail {
namespace {

/// Lets tinyobjloader read our buffer without copying it into a stringstream.
class MemoryBuf : public std::streambuf {
 public:
  MemoryBuf(char* begin, char* end) { setg(begin, begin, end); }
};

/// Keywords we accept and ignore (OBJ statements that do not describe a triangle mesh).
bool is_ignored_keyword(std::string_view k) {
  static constexpr std::array<std::string_view, 31> known = {
      "o",    "g",    "s",     "usemtl", "mtllib", "vp",    "cstype", "deg",
      "bmat", "step", "curv",  "curv2",  "surf",   "parm",  "trim",   "hole",
      "scrv", "sp",   "end",   "con",    "mg",     "bevel", "c_interp", "d_interp",
      "lod",  "maplib", "usemap", "shadow_obj", "trace_obj", "ctech", "stech"};
  for (auto s : known)
    if (k == s) return true;
  return false;
}

struct Counts {
  std::int64_t v = 0, vt = 0, vn = 0;
};

/// Resolves one OBJ index (1-based, or negative = relative to the elements defined so far).
/// \return the 0-based index; fails with a message naming the line otherwise.
std::int64_t resolve_index(const std::string& file, std::size_t line, std::string_view token,
                           std::string_view part, const char* what, std::int64_t defined_so_far,
                           std::int64_t total) {
  std::int64_t idx = 0;
  if (!parse_int(part, idx))
    fail(file, line, std::string("non-integer ") + what + " index '" + printable(part) +
                         "' in face vertex '" + printable(token) + "'");
  if (idx == 0)
    fail(file, line, std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
  if (idx > 0) {
    if (idx > total)
      fail(file, line, std::string(what) + " index " + std::to_string(idx) + " out of range [1, " +
                           std::to_string(total) + "]");
    return idx - 1;
  }
  // idx < 0 here; compared as idx < −defined (not −idx > defined: −INT64_MIN overflows).
  if (idx < -defined_so_far)
    fail(file, line, "relative " + std::string(what) + " index " + std::to_string(idx) +
                         " out of range: only " + std::to_string(defined_so_far) +
                         " defined before this line");
  return defined_so_far + idx;
}

}  // namespace

Mesh read_obj(const std::string& file, std::string& data, MeshReadReport* report) {
  if (is_blank(data)) fail(file, 0, "empty file (no vertices, no faces)");
  MeshBuilder b;
  Counts total;
  std::size_t faces = 0, ignored_elements = 0, unknown = 0, first_unknown_line = 0;
  std::string first_unknown;
  bool all_colored = true;
  char* const base = data.data();
  // tinyobjloader splits on ' ' and '\t' only; make our scan and its parse see the same tokens.
  std::replace_if(data.begin(), data.end(), [](char c) { return c == '\v' || c == '\f'; }, ' ');

  // Pass 1: validate and parse v/vt/vn exactly; neutralise everything tinyobjloader need not see.
  {
    LineCursor cursor(data.data(), data.data() + data.size());
    std::string_view raw;
    double values[8];
    while (cursor.next(raw)) {
      const std::size_t line = cursor.line_number();
      if (std::memchr(raw.data(), '\0', raw.size()))
        fail(file, line, "NUL byte: this is binary data, not an OBJ text file");
      std::size_t hash = raw.find('#');
      if (hash != std::string_view::npos) {
        // Blank trailing comments in place: tinyobjloader would read "f 1 2 3 # x" as a bad index.
        std::memset(base + (raw.data() - base) + hash, ' ', raw.size() - hash);
        raw = raw.substr(0, hash);
      }
      Tokens tokens(raw);
      std::string_view kw;
      if (!tokens.next(kw)) continue;
      auto comment_out = [&] { base[kw.data() - base] = '#'; };
      if (kw == "v" || kw == "vt" || kw == "vn") {
        int n = 0;
        std::string_view t;
        while (tokens.next(t)) {
          if (n == 7)
            fail(file, line, "too many values on a '" + std::string(kw) + "' line");
          NumberStatus st = parse_double(t, values[n]);
          if (st == NumberStatus::not_a_number)
            fail(file, line, "non-numeric token '" + printable(t) + "' in '" + std::string(kw) + "' line");
          if (st == NumberStatus::not_finite)
            fail(file, line, "value '" + printable(t) + "' is not finite (NaN or Inf) in '" +
                                 std::string(kw) + "' line");
          ++n;
        }
        if (kw == "v") {
          if (n < 3) fail(file, line, "vertex has " + std::to_string(n) + " coordinates (3 needed)");
          b.positions.insert(b.positions.end(), values, values + 3);
          if (n >= 6) {
            b.colors.insert(b.colors.end(), values + 3, values + 6);
          } else {
            all_colored = false;
          }
          ++total.v;
        } else if (kw == "vt") {
          if (n < 1 || n > 3)
            fail(file, line, "texture coordinate has " + std::to_string(n) + " values (1 to 3 expected)");
          b.uvs.push_back(values[0]);
          b.uvs.push_back(n >= 2 ? values[1] : 0.0);
          ++total.vt;
        } else {
          if (n != 3) fail(file, line, "normal has " + std::to_string(n) + " values (3 expected)");
          b.normals.insert(b.normals.end(), values, values + 3);
          ++total.vn;
        }
      } else if (kw == "f") {
        ++faces;  // validated in pass 2, once the totals are known
      } else if (kw == "l" || kw == "p") {
        ++ignored_elements;
        comment_out();
      } else {
        if (!is_ignored_keyword(kw)) {
          if (unknown++ == 0) {
            first_unknown = printable(kw);
            first_unknown_line = line;
          }
        }
        comment_out();
      }
    }
  }
  if (total.v == 0) fail(file, 0, "no vertices: the file has no 'v' lines");
  if (total.v > INT_MAX) fail(file, 0, "more than 2^31-1 vertices");
  if (faces == 0) fail(file, 0, "no faces: the file has " + std::to_string(total.v) + " vertices but no 'f' lines");

  // Pass 2: validate every face line against the counts (negative indices are relative).
  {
    LineCursor cursor(data.data(), data.data() + data.size());
    std::string_view raw;
    Counts so_far;
    while (cursor.next(raw)) {
      Tokens tokens(raw);
      std::string_view kw;
      if (!tokens.next(kw)) continue;
      if (kw == "v") { ++so_far.v; continue; }
      if (kw == "vt") { ++so_far.vt; continue; }
      if (kw == "vn") { ++so_far.vn; continue; }
      if (kw != "f") continue;
      const std::size_t line = cursor.line_number();
      std::string_view t;
      int corners = 0;
      while (tokens.next(t)) {
        std::string_view parts[3];
        int np = 0;
        std::size_t start = 0;
        for (;;) {
          std::size_t slash = t.find('/', start);
          if (np == 3) fail(file, line, "malformed face vertex '" + printable(t) + "' (expected v, v/vt, v//vn or v/vt/vn)");
          parts[np++] = t.substr(start, slash == std::string_view::npos ? std::string_view::npos : slash - start);
          if (slash == std::string_view::npos) break;
          start = slash + 1;
        }
        if (parts[0].empty() || (np == 2 && parts[1].empty()) || (np == 3 && parts[2].empty()))
          fail(file, line, "malformed face vertex '" + printable(t) + "' (expected v, v/vt, v//vn or v/vt/vn)");
        resolve_index(file, line, t, parts[0], "face", so_far.v, total.v);
        if (np >= 2 && !parts[1].empty())
          resolve_index(file, line, t, parts[1], "texture coordinate", so_far.vt, total.vt);
        if (np == 3) resolve_index(file, line, t, parts[2], "normal", so_far.vn, total.vn);
        ++corners;
      }
      if (corners < 3)
        fail(file, line, "face has " + std::to_string(corners) + " vertices (a face needs at least 3)");
    }
  }

  // tinyobjloader walks the validated text and hands us each face (its callback API keeps
  // no per-face storage, which matters at millions of faces). Indices arrive raw: 1-based,
  // negative = relative, 0 = absent; we resolve them and fan-triangulate ourselves.
  struct Sink {
    MeshBuilder* b;
    Counts total;
    Counts seen;
    std::size_t faces = 0, faces_with_uv = 0, faces_with_n = 0;
    bool all_uv = true, all_n = true, bad = false;
    std::vector<int> pv, puv, pn;
  } sink{&b, total, {}, 0, 0, 0, true, true, false, {}, {}, {}};
  tinyobj::callback_t cb;
  cb.vertex_cb = [](void* u, tinyobj::real_t, tinyobj::real_t, tinyobj::real_t, tinyobj::real_t) {
    ++static_cast<Sink*>(u)->seen.v;
  };
  cb.normal_cb = [](void* u, tinyobj::real_t, tinyobj::real_t, tinyobj::real_t) { ++static_cast<Sink*>(u)->seen.vn; };
  cb.texcoord_cb = [](void* u, tinyobj::real_t, tinyobj::real_t, tinyobj::real_t) { ++static_cast<Sink*>(u)->seen.vt; };
  cb.index_cb = [](void* u, tinyobj::index_t* idx, int n) {
    auto* k = static_cast<Sink*>(u);
    auto resolve = [k](int raw, std::int64_t so_far, std::int64_t total) -> int {
      std::int64_t i = raw > 0 ? raw - 1 : so_far + raw;
      if (raw == 0 || i < 0 || i >= total) {
        k->bad = true;
        return 0;
      }
      return static_cast<int>(i);
    };
    k->pv.clear();
    k->puv.clear();
    k->pn.clear();
    bool has_uv = true, has_n = true;
    for (int c = 0; c < n; ++c) {
      k->pv.push_back(resolve(idx[c].vertex_index, k->seen.v, k->total.v));
      has_uv = has_uv && idx[c].texcoord_index != 0;
      has_n = has_n && idx[c].normal_index != 0;
      k->puv.push_back(has_uv ? resolve(idx[c].texcoord_index, k->seen.vt, k->total.vt) : -1);
      k->pn.push_back(has_n ? resolve(idx[c].normal_index, k->seen.vn, k->total.vn) : -1);
    }
    ++k->faces;
    k->faces_with_uv += has_uv ? 1 : 0;
    k->faces_with_n += has_n ? 1 : 0;
    k->all_uv = k->all_uv && has_uv;
    k->all_n = k->all_n && has_n;
    if (n >= 3)
      k->b->add_polygon(k->pv.data(), k->all_uv ? k->puv.data() : nullptr, k->all_n ? k->pn.data() : nullptr,
                        static_cast<std::size_t>(n));
  };
  std::string warn, err;
  MemoryBuf buf(data.data(), data.data() + data.size());
  std::istream in(&buf);
  bool ok = tinyobj::LoadObjWithCallback(in, cb, &sink, nullptr, &warn, &err);
  if (!ok) fail(file, 0, "tinyobjloader: " + printable(err));
  if (sink.bad || sink.seen.v != total.v || sink.faces != faces)
    fail(file, 0, "tinyobjloader read " + std::to_string(sink.seen.v) + " vertices and " +
                      std::to_string(sink.faces) + " faces where our scan found " + std::to_string(total.v) +
                      " and " + std::to_string(faces) + " (unsupported OBJ syntax?)");
  const std::size_t faces_with_uv = sink.faces_with_uv, faces_with_n = sink.faces_with_n;
  const bool all_uv = sink.all_uv, all_n = sink.all_n;
  if (!all_uv) {
    if (faces_with_uv > 0)
      b.warnings.push_back("texture coordinates dropped: only " + std::to_string(faces_with_uv) +
                           " of " + std::to_string(faces) + " faces have them");
    b.tri_uv.clear();
    b.uvs.clear();
  }
  if (!all_n) {
    if (faces_with_n > 0)
      b.warnings.push_back("normals dropped: only " + std::to_string(faces_with_n) + " of " +
                           std::to_string(faces) + " faces have them");
    b.tri_normal.clear();
    b.normals.clear();
  }
  if (!all_colored) {
    const std::size_t colored = b.colors.size() / 3;
    if (colored > 0)
      b.warnings.push_back("vertex colours dropped: only " + std::to_string(colored) + " of " +
                           std::to_string(total.v) + " vertices " + (colored == 1 ? "has" : "have") + " them");
    b.colors.clear();
  }
  {  // as OFF and PLY do: colours are 0..1, anything outside is clamped and said so
    std::size_t clamped = 0;
    for (double& c : b.colors) {
      if (c < 0.0 || c > 1.0) ++clamped;
      c = std::clamp(c, 0.0, 1.0);
    }
    if (clamped > 0)
      b.warnings.push_back("clamped " + std::to_string(clamped) + " vertex colour components outside 0..1");
  }
  if (ignored_elements > 0)
    b.warnings.push_back("ignored " + std::to_string(ignored_elements) + " line/point elements ('l', 'p')");
  if (unknown > 0)
    b.warnings.push_back("ignored " + std::to_string(unknown) + " line(s) with unknown keywords (first: '" +
                         first_unknown + "' at line " + std::to_string(first_unknown_line) + ")");
  return b.build(file, report);
}

void write_obj(std::FILE* f, const Mesh& mesh, const std::string& file) {
  const bool uv = mesh.UV.rows() > 0 && mesh.F_uv.rows() == mesh.F.rows();
  const bool nrm = mesh.N.rows() > 0 && mesh.F_normal.rows() == mesh.F.rows();
  const bool colors = mesh.vertex_colors.rows() == mesh.V.rows() && mesh.V.rows() > 0;
  std::string out = "# arapedit\n";
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i) {
    out += 'v';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_double(out, mesh.V(i, k));
    }
    if (colors)
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_double(out, mesh.vertex_colors(i, k));
      }
    out += '\n';
    flush_chunk(f, out, file);
  }
  if (uv)
    for (Eigen::Index i = 0; i < mesh.UV.rows(); ++i) {
      out += "vt ";
      append_double(out, mesh.UV(i, 0));
      out += ' ';
      append_double(out, mesh.UV(i, 1));
      out += '\n';
      flush_chunk(f, out, file);
    }
  if (nrm)
    for (Eigen::Index i = 0; i < mesh.N.rows(); ++i) {
      out += "vn";
      for (int k = 0; k < 3; ++k) {
        out += ' ';
        append_double(out, mesh.N(i, k));
      }
      out += '\n';
      flush_chunk(f, out, file);
    }
  for (Eigen::Index t = 0; t < mesh.F.rows(); ++t) {
    out += 'f';
    for (int k = 0; k < 3; ++k) {
      out += ' ';
      append_int(out, mesh.F(t, k) + 1LL);
      if (uv || nrm) {
        out += '/';
        if (uv) append_int(out, mesh.F_uv(t, k) + 1LL);
        if (nrm) {
          out += '/';
          append_int(out, mesh.F_normal(t, k) + 1LL);
        }
      }
    }
    out += '\n';
    flush_chunk(f, out, file);
  }
  flush_chunk(f, out, file, true);
}

}  // namespace arapedit::mesh_io_detail
