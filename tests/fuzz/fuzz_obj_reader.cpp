// libFuzzer target: the OBJ reader on arbitrary bytes (see fuzz_mesh_reader.h for the checks).
#include "fuzz_mesh_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  arapedit::fuzz::fuzz_mesh_reader(data, size, arapedit::fuzz::MeshFormat::obj, "fuzz.obj");
  return 0;
}
