// `arapedit render (MESH | --session S.json) -o shot.png [--size 1280x800] [--camera ...]
//                  [--wireframe] [--show-handles] [--deformed] [--flat] [--no-grid]
//                  [--color distortion|stiffness [--color-map M] [--color-range MAX]] ...`
// Renders headlessly through OSMesa (no display needed) with the editor's renderer and writes
// the PNG atomically.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli/commands.h"
#include "apps/cli/option_checks.h"
#include "apps/cli/output_checks.h"
#include "session/saved_claim.h"
#include "geometry/atomic_file.h"
#include "geometry/errors.h"
#include "geometry/number_parsing.h"
#include "geometry/text_blanks.h"
#include "geometry/mesh_io.h"
#include "render/camera.h"
#include "render/headless_renderer.h"
#include "render/png_io.h"
#include "render/scalar_range.h"
#include "session/session.h"
#include "solver/arap_solver.h"

namespace arapedit::cli {
namespace {

struct RenderArguments {
  std::string mesh;
  std::string session;
  std::string output;
  std::string size = "1280x800";
  std::string camera;
  double fov = 30.0;
  bool fov_given = false;  ///< --fov overrides a session camera's field of view
  bool up_given = false;   ///< --up overrides a session camera's up axis
  bool color_map_given = false;  ///< --color-map given (an empty value is refused, not the default)
  bool color_range_given = false;
  bool from_rest = false;  ///< --deformed solves from rest, not from the session's saved pose
  std::string up = "y";
  bool wireframe = false;
  bool flat = false;
  bool show_handles = false;
  bool deformed = false;
  bool no_grid = false;
  bool no_gradient = false;
  int samples = 8;
  std::string color = "none";  ///< none | distortion | stiffness
  std::string color_map;       ///< empty: sequential for distortion, diverging for stiffness
  double color_range = 0.0;    ///< distortion value shown as the last colour (0 = automatic)
};

void parse_size(const std::string& text, int& width, int& height) {
  const auto x = text.find('x');
  bool ok = x != std::string::npos;
  if (ok) {
    try {
      std::size_t used_w = 0, used_h = 0;
      const std::string w = text.substr(0, x), h = text.substr(x + 1);
      width = std::stoi(w, &used_w);
      height = std::stoi(h, &used_h);
      ok = used_w == w.size() && used_h == h.size();
    } catch (const std::exception&) {
      ok = false;
    }
  }
  // 8192 a side is 67 megapixels, drawn in ~10 s; 16384 took 77 s and 7 GB on llvmpipe.
  constexpr int kMaxSide = 8192;
  if (!ok || width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
    throw UsageError("render", "--size '" + text + "': expected WIDTHxHEIGHT, each in 1.." + std::to_string(kMaxSide) +
                                   " (e.g. 1280x800)");
}

std::vector<double> parse_numbers(const std::string& text, const char* option) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    // Blanks around an item are fine ("30, 20"), as std::stod took them.
    const std::string number(trim_blanks(item));
    double v = 0.0;
    if (parse_double(number, v) != NumberStatus::ok)
      throw UsageError("render", std::string(option) + " '" + text + "': " + quoted_token(item) + " is not a finite number");
    values.push_back(v);
  }
  return values;
}

/// The coordinates the renderer is given. GL draws in float, whose range and precision a mesh
/// 1e-20 or 1e20 across leaves (nothing drawn, lighting lost): such a mesh is divided by a
/// power of ten that brings it to [1, 10) across (ten, so the ground grid's decimal spacing
/// keeps meaning mesh units), and one far from the origin for its size (a float could not tell
/// its vertices apart) is moved to it as well. A mesh of ordinary size and place is given as it
/// is: drawn bit for bit as before, its printed camera exact.
struct RenderFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double scale = 1.0;
  std::vector<char> drawn;  ///< per vertex: used by a triangle (the others are not drawn: put at 0)

  Eigen::Vector3d drawn_center = Eigen::Vector3d::Zero();  ///< of the drawn vertices, in frame units

  [[nodiscard]] Eigen::MatrixX3d to_frame(const Eigen::MatrixX3d& world) const {
    Eigen::MatrixX3d p = (world.rowwise() - origin.transpose()) / scale;
    // A vertex no triangle uses is not drawn; one a float cannot hold (1e200 away) would refuse
    // the picture, and is put at the drawn mesh's centre instead (where it moves no bounds).
    constexpr double kFloatSafe = 1e30;
    for (Eigen::Index v = 0; v < p.rows(); ++v)
      if (!drawn[static_cast<std::size_t>(v)] && !(p.row(v).cwiseAbs().maxCoeff() <= kFloatSafe))
        p.row(v) = drawn_center.transpose();
    return p;
  }
  [[nodiscard]] Eigen::Vector3d point_to_frame(const Eigen::Vector3d& world) const { return (world - origin) / scale; }
  [[nodiscard]] Eigen::Vector3d point_to_world(const Eigen::Vector3d& p) const { return p * scale + origin; }
};

RenderFrame render_frame(const Mesh& mesh, const Eigen::MatrixX3d& shown) {
  RenderFrame frame;
  frame.drawn = vertices_in_triangles(mesh.num_vertices(), mesh.F);
  if (mesh.F.rows() == 0) return frame;
  const BoundingBox rest = bounding_box_of_faces(mesh.V, mesh.F), posed = bounding_box_of_faces(shown, mesh.F);
  BoundingBox box;
  box.min = rest.min.cwiseMin(posed.min);
  box.max = rest.max.cwiseMax(posed.max);
  const double size = box.diagonal();
  if (std::isfinite(size) && size > 0.0) {
    if (size < 1e-4 || size > 1e6) frame.scale = std::pow(10.0, std::floor(std::log10(size)));
    if (box.center().cwiseAbs().maxCoeff() > 1e3 * size) frame.origin = box.center();
  }
  frame.drawn_center = frame.point_to_frame(box.center());
  return frame;
}

/// camera_reach_problem's words for a camera and box in frame units, in the user's (world) units.
std::string world_reach_problem(const OrbitCamera& camera, const BoundingBox& drawn, const RenderFrame& frame) {
  OrbitCamera world = camera;
  world.distance *= frame.scale;
  world.target = frame.point_to_world(camera.target);
  BoundingBox world_drawn;
  world_drawn.min = frame.point_to_world(drawn.min);
  world_drawn.max = frame.point_to_world(drawn.max);
  return camera_reach_problem(world, world_drawn);
}

/// --camera YAW,PITCH[,DISTANCE[,TX,TY,TZ]]: angles in degrees; distance and target in mesh
/// units (converted into `frame`'s); what is left out comes from framing the mesh.
OrbitCamera make_camera(const RenderArguments& args, const Eigen::MatrixX3d& frame_points, double aspect, UpAxis up,
                        const std::optional<SessionCamera>& session_camera, const RenderFrame& frame) {
  OrbitCamera camera;
  camera.up_axis = up;
  camera.yaw_degrees = OrbitCamera::kDefaultYaw;
  camera.pitch_degrees = OrbitCamera::kDefaultPitch;
  camera.fov_y_degrees = args.fov;
  camera.frame_points(frame_points, aspect);
  const BoundingBox drawn = bounding_box(frame_points);
  if (args.camera.empty()) {
    if (session_camera) {
      OrbitCamera saved = camera;
      saved.target = frame.point_to_frame(session_camera->target);
      saved.yaw_degrees = session_camera->yaw_degrees;
      saved.pitch_degrees = session_camera->pitch_degrees;
      saved.distance = session_camera->distance / frame.scale;
      if (!args.fov_given) saved.fov_y_degrees = session_camera->fov_degrees;
      if (!camera_reach_problem(saved, drawn).empty()) {
        std::fprintf(stderr, "warning: %s: camera: %s; the mesh is framed instead\n", args.session.c_str(),
                     world_reach_problem(saved, drawn, frame).c_str());
        camera.fov_y_degrees = saved.fov_y_degrees;
        camera.frame_points(frame_points, aspect);
      } else {
        camera = saved;
      }
    }
    return camera;
  }
  const std::vector<double> v = parse_numbers(args.camera, "--camera");
  if (v.size() != 2 && v.size() != 3 && v.size() != 6)
    throw UsageError("render", "--camera '" + args.camera +
                            "': expected YAW,PITCH or YAW,PITCH,DISTANCE or YAW,PITCH,DISTANCE,TX,TY,TZ");
  camera.yaw_degrees = std::remainder(v[0], 360.0);  // an angle: a huge one would lose the view to rounding
  camera.pitch_degrees = v[1];
  if (v[1] < -89.0 || v[1] > 89.0) throw UsageError("render", "--camera: pitch must be within [-89, 89] degrees");
  camera.frame_points(frame_points, aspect);  // target and distance for the new angles
  if (v.size() >= 3) {
    if (!(v[2] > 0.0)) throw UsageError("render", "--camera: distance must be positive");
    camera.distance = v[2] / frame.scale;
  }
  if (v.size() == 6) camera.target = frame.point_to_frame(Eigen::Vector3d(v[3], v[4], v[5]));
  if (!camera_reach_problem(camera, drawn).empty())
    throw UsageError("render", "--camera '" + args.camera + "': " + world_reach_problem(camera, drawn, frame) +
                                   " (nothing of the mesh would be seen)");
  return camera;
}

void run_render(const RenderArguments& args) {
  if (args.session.empty() == args.mesh.empty())
    throw UsageError("render", args.session.empty() ? "render: give MESH or --session S.json"
                                                    : "render: give either MESH or --session S.json, not both");
  if (args.from_rest && !args.deformed) throw UsageError("render", "render: --from-rest needs --deformed");
  if (args.session.empty() && (args.show_handles || args.deformed))
    throw UsageError("render", "render: --show-handles and --deformed need --session S.json");
  {  // the output's mistakes before the mesh loads and the picture is drawn
    const std::string ext = lower_case_extension(args.output);
    std::error_code ec;
    if (std::filesystem::is_directory(args.output, ec)) throw IOError(args.output + ": is a directory");
    if (ext != ".png") throw UsageError("render", args.output + ": render writes PNG: name the output *.png");
    refuse_overwriting_inputs("render", args.output, {args.mesh, args.session});
    check_atomic_write_target(args.output);
  }
  if (args.up != "y" && args.up != "z") throw UsageError("render", "--up '" + args.up + "': expected y or z");
  if (args.color != "none" && args.color != "distortion" && args.color != "stiffness")
    throw UsageError("render", "--color '" + args.color + "': expected none, distortion or stiffness");
  if (args.color != "none" && args.session.empty())
    throw UsageError("render", "render: --color " + args.color + " needs --session S.json");
  const ColorMap color_map = [&] {
    if (!args.color_map_given) return args.color == "stiffness" ? ColorMap::diverging : ColorMap::sequential;
    try {
      return color_map_from_string(args.color_map);
    } catch (const InvalidInputError& e) {
      throw UsageError("render", std::string("--color-map: ") + e.what());
    }
  }();
  // Options of a colouring not asked for would be ignored: named instead.
  if (args.color == "none" && args.color_map_given)
    throw UsageError("render", "render: --color-map colours the surface with --color distortion or stiffness; give "
                               "--color too");
  if (args.color == "none" && args.color_range_given)
    throw UsageError("render", "render: --color-range sets where --color distortion's scale ends; give --color "
                               "distortion too");
  if (args.color == "stiffness" && args.color_range_given)
    throw UsageError("render", "render: --color-range sets where --color distortion's scale ends; stiffness has its "
                               "fixed log scale 0.1..10");
  int width = 0, height = 0;
  parse_size(args.size, width, height);
  UpAxis up = args.up == "z" ? UpAxis::z : UpAxis::y;

  Mesh mesh;
  std::optional<Session> session;
  std::optional<Eigen::MatrixX3d> start_pose;  // --deformed starts from the session's saved pose
  bool saved_converged = false;                // and shows it as it is when it was saved converged
  if (!args.mesh.empty()) {
    MeshReadReport report;
    mesh = read_mesh(args.mesh, &report);
    for (const auto& w : report.warnings) std::fprintf(stderr, "warning: %s: %s\n", args.mesh.c_str(), w.c_str());
  } else {
    LoadedSession loaded = open_session_with_mesh(args.session);
    for (const auto& w : loaded.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
    refuse_overwriting_inputs("render", args.output,
                              {loaded.session.mesh_path.string(),
                               loaded.session.pose ? loaded.session.pose->path.string() : std::string()});
    mesh = std::move(loaded.mesh);
    session = std::move(loaded.session);
    if (loaded.pose && !args.from_rest) {
      start_pose = std::move(loaded.pose);
      saved_converged = loaded.session.pose->converged;
    }
    if (!args.up_given && session->camera && session->camera->z_up) up = UpAxis::z;  // as the editor showed it
  }

  // One precompute serves the claim's check, the solve and the distortion colours.
  std::optional<ArapSolver> built;
  const auto session_solver = [&]() -> ArapSolver& {
    if (!built) built.emplace(mesh, session->solver);
    return *built;
  };
  Eigen::MatrixX3d shown = mesh.V;
  if (args.deformed) {
    const Constraints constraints = session_constraints(*session, mesh.V, args.session);
    if (constraints.indices.empty())
      throw InvalidInputError(args.session + ": --deformed needs a handle group with vertices" +
                              (session->groups.empty() ? std::string(" (the session has no groups)")
                                                       : " (its " + std::to_string(session->groups.size()) +
                                                             " groups are empty)"));
    if (start_pose && saved_converged) {
      const std::string problem =
          saved_claim_problem(session_solver(), constraints, *start_pose, session->pose->energy);
      if (!problem.empty()) {
        std::fprintf(stderr, "warning: %s\n", ignored_claim_warning(args.session, problem).c_str());
        saved_converged = false;
      }
    }
    if (start_pose && saved_converged) {
      // The session's answer, as the editor shows it (deform writes it the same way).
      std::printf("solve: the session's saved pose, saved converged: shown as it is, without iterating "
                  "(--from-rest solves)\n");
      shown = *start_pose;
    } else {
      if (start_pose) std::printf("start: the session's saved pose (--from-rest: the rest pose)\n");
      ArapSolver& solver = session_solver();
      solver.set_constrained_vertices(constraints.indices);
      const SolveResult result =
          solver.solve(constraints.targets, start_pose ? &*start_pose : nullptr, session_solve_options(*session));
      if (result.status == SolveStatus::no_free_vertices)
        std::printf("solve: %s, energy %.6g\n", to_string(result.status), result.energy);
      else
        std::printf("solve: %s after %d iteration%s, energy %.6g\n", to_string(result.status), result.iterations,
                    result.iterations == 1 ? "" : "s", result.energy);
      shown = result.positions;
    }
  }

  const RenderFrame frame = render_frame(mesh, shown);
  HeadlessRenderer headless(args.samples);
  Renderer& renderer = headless.renderer();
  renderer.set_mesh(frame.to_frame(mesh.V), mesh.F);  // rest pose: the ground plane stays under it
  if (args.deformed) renderer.update_positions(frame.to_frame(shown));

  if (args.show_handles) {
    std::vector<HandleMarker> markers;
    for (const auto& group : session->groups) {
      if (!group.visible) continue;
      const Rgb color = {static_cast<float>(group.color.x()), static_cast<float>(group.color.y()),
                         static_cast<float>(group.color.z())};
      for (int v : group.vertices)
        markers.push_back({v, group.role == HandleRole::anchor ? MarkerRole::anchor : MarkerRole::movable, color});
    }
    renderer.set_handles(markers);
  }

  if (args.color == "distortion") {
    // Per-vertex local energy over the cell's rest energy, with the session's energy variant:
    // 0 where the pose is rigid, ≈ squared relative stretch elsewhere.
    const Eigen::VectorXd distortion = session_solver().vertex_distortion(shown);
    const double high = args.color_range > 0.0 ? args.color_range : robust_upper(distortion);
    renderer.set_scalar_field(distortion, 0.0, high);
    std::printf("distortion: max %.4g, mean %.4g, colour range [0, %.4g]%s\n", distortion.maxCoeff(),
                distortion.mean(), high, args.deformed ? "" : " (rest pose: use --deformed for the solved pose)");
  } else if (args.color == "stiffness") {
    // Painted rigidity k (1 = unpainted) on a log scale: 0.1 → first colour, 1 → middle, 10 → last.
    const auto& k = session->solver.vertex_stiffness;
    Eigen::VectorXd t = Eigen::VectorXd::Zero(mesh.num_vertices());
    for (Eigen::Index i = 0; i < t.size() && i < static_cast<Eigen::Index>(k.size()); ++i)
      t[i] = std::log10(k[static_cast<std::size_t>(i)]);
    renderer.set_scalar_field(t, -1.0, 1.0);
  }

  RenderStyle style;
  style.color_map = color_map;
  style.show_scalar_field = args.color != "none";
  style.wireframe = args.wireframe;
  style.flat_shading = args.flat;
  style.show_handles = args.show_handles;
  style.ground_grid = !args.no_grid;
  style.background_gradient = !args.no_gradient;
  if (args.no_gradient) style.background_bottom = {1.0f, 1.0f, 1.0f};
  // Scale line widths and discs with the image so large renders keep their proportions.
  style.pixel_ratio = static_cast<float>(std::max(1.0, std::min(width, height) / 800.0));

  // With --deformed, frame rest and pose together: the same camera then suits both shots.
  // Only vertices a triangle uses count: a stray unreferenced one is not drawn, and framing it
  // could shrink the mesh to a speck.
  std::vector<Eigen::Index> framed;
  for (Eigen::Index v = 0; v < mesh.V.rows(); ++v)
    if (frame.drawn[static_cast<std::size_t>(v)]) framed.push_back(v);
  Eigen::MatrixX3d frame_points(static_cast<Eigen::Index>(framed.size()) * (args.deformed ? 2 : 1), 3);
  for (std::size_t k = 0; k < framed.size(); ++k) {
    frame_points.row(static_cast<Eigen::Index>(k)) = frame.point_to_frame(shown.row(framed[k]).transpose());
    if (args.deformed)
      frame_points.row(static_cast<Eigen::Index>(framed.size() + k)) =
          frame.point_to_frame(mesh.V.row(framed[k]).transpose());
  }
  const OrbitCamera camera = make_camera(args, frame_points, static_cast<double>(width) / height, up,
                                         session ? session->camera : std::nullopt, frame);
  const Image image = headless.render(camera, width, height, style);
  check_stdout_before_writing(args.output);
  write_png(args.output, image);
  // Full precision: the printed options reproduce the picture exactly.
  const Eigen::Vector3d world_target = frame.point_to_world(camera.target);
  std::printf("wrote %s (%dx%d, %d vertices, --camera %.17g,%.17g,%.17g,%.17g,%.17g,%.17g --fov %.17g%s, %dx MSAA)\n",
              args.output.c_str(), width, height, mesh.num_vertices(), camera.yaw_degrees, camera.pitch_degrees,
              camera.distance * frame.scale, world_target.x(), world_target.y(), world_target.z(), camera.fov_y_degrees,
              up == UpAxis::z ? " --up z" : "", std::max(headless.samples(), 1));
}

}  // namespace

void add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a mesh or a session to PNG headlessly (OSMesa; no display needed)");
  cmd->add_option("mesh", args->mesh, "Mesh to render (.obj, .off, .ply)");
  cmd->add_option("--session,-s", args->session, "Session file: renders its mesh (and handles, pose)");
  cmd->add_option("--output,-o", args->output, "Output PNG (written atomically)")->required();
  cmd->add_option("--size", args->size, "Image size WIDTHxHEIGHT (default 1280x800)");
  cmd->add_option("--camera", args->camera,
                  "YAW,PITCH[,DISTANCE[,TX,TY,TZ]]: orbit angles in degrees (yaw about the up axis, 0 = front "
                  "view from +Z for y-up; pitch = elevation), distance and target in mesh units. Omitted parts "
                  "frame the mesh; default: the session's camera, else a 3/4 view (35,20). The command prints "
                  "the camera it used, to reuse for a matching shot");
  // Beyond 170° the framing runs away (the view's edge is a tangent to infinity).
  cmd->add_option("--fov", args->fov,
                  "Vertical field of view in degrees, in [1, 170] (default 30, or the session camera's)")
      ->check(finite_number_in(kMinFovDegrees, false, kMaxFovDegrees));
  cmd->add_flag("--from-rest", args->from_rest,
                "With --deformed: solve from the rest pose, not from the pose the session was saved with");
  cmd->add_option("--up", args->up, "World up axis: y (default; a session's camera may say z) or z");
  cmd->add_flag("--wireframe", args->wireframe, "Overlay the triangle edges");
  cmd->add_flag("--flat", args->flat, "Flat shading (one normal per face)");
  cmd->add_flag("--show-handles", args->show_handles, "Draw the session's handle vertices (needs --session)");
  cmd->add_flag("--deformed", args->deformed, "Render the solved pose of the session (needs --session)");
  cmd->add_flag("--no-grid", args->no_grid, "No ground grid or contact shadow");
  cmd->add_flag("--no-gradient", args->no_gradient, "Plain white background instead of the gradient");
  cmd->add_option("--color", args->color,
                  "Colour the surface per vertex: none (default), distortion (local ARAP energy of the shown pose "
                  "over the cell's rest energy, with the session's energy variant; use with --deformed) or "
                  "stiffness (the session's painted rigidity, log scale 0.1..10); needs --session");
  cmd->add_option("--color-map", args->color_map,
                  "sequential, rainbow or diverging (default: sequential for distortion, diverging for stiffness)");
  cmd->add_option("--color-range", args->color_range,
                  "Distortion value shown as the last colour (default 0 = the 98th percentile of the mesh)")
      ->check(finite_number_in(0.0, false));
  cmd->add_option("--samples", args->samples, "MSAA samples (default 8; clamped to what OSMesa offers; 0 = off)")
      ->check(integer_in(0, 64));
  cmd->callback([args, cmd] {
    args->fov_given = cmd->count("--fov") > 0;
    args->up_given = cmd->count("--up") > 0;
    args->color_map_given = cmd->count("--color-map") > 0;
    args->color_range_given = cmd->count("--color-range") > 0;
    run_render(*args);
  });
}

}  // namespace arapedit::cli
