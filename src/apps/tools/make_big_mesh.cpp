// arapedit_make_big_mesh IN_MESH OUT_MESH OUT_CONSTRAINTS [MIN_VERTICES]
//
// Makes a big-input test case for the CLI (issue 9): IN_MESH refined by midpoint subdivision
// until it has at least MIN_VERTICES vertices (default 2,000,000), written to OUT_MESH, and the
// benchmark scenario's constraints for it (lowest 5% fixed, highest 5% rotated and moved; see
// solver/benchmark_scenario.h) written to OUT_CONSTRAINTS for `arapedit deform -c`.
// Both files can be hundreds of MB: point them at a scratch folder, not at the repository.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "geometry/mesh_io.h"
#include "geometry/procedural_shapes.h"
#include "session/constraints_file.h"
#include "solver/benchmark_scenario.h"

int main(int argc, char** argv) {
  if (argc != 4 && argc != 5) {
    std::fprintf(stderr, "usage: arapedit_make_big_mesh IN_MESH OUT_MESH OUT_CONSTRAINTS [MIN_VERTICES]\n");
    return 2;
  }
  try {
    const long long min_vertices = argc == 5 ? std::atoll(argv[4]) : 2000000LL;
    if (min_vertices < 1 || min_vertices > 100000000LL) {
      std::fprintf(stderr, "arapedit_make_big_mesh: MIN_VERTICES must be in [1, 1e8]\n");
      return 2;
    }
    arapedit::Mesh mesh = arapedit::read_mesh(argv[1]);
    std::printf("%s: %d vertices, %d triangles\n", argv[1], mesh.num_vertices(), mesh.num_faces());
    while (mesh.num_vertices() < min_vertices) {
      // UVs and normals would not follow the new vertices: keep only what the solver uses.
      arapedit::Mesh plain;
      plain.V = std::move(mesh.V);
      plain.F = std::move(mesh.F);
      mesh = arapedit::subdivide_midpoint(plain);
      std::printf("subdivided: %d vertices, %d triangles\n", mesh.num_vertices(), mesh.num_faces());
    }
    arapedit::write_mesh(argv[2], mesh);
    const arapedit::BenchmarkScenario scenario = arapedit::make_benchmark_scenario(mesh);
    arapedit::write_constraints_file(argv[3], scenario.constraints);
    std::printf("wrote %s and %s (%zu constraints: %zu fixed, %zu handle)\n", argv[2], argv[3],
                scenario.constraints.indices.size(), scenario.fixed.size(), scenario.handle.size());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "arapedit_make_big_mesh: error: %s\n", e.what());
    return 1;
  }
}
