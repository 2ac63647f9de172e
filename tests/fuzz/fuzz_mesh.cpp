// The mesh loaders (load_mesh): OBJ, PLY, .gltf or .glb, as TRIVIEW_FUZZ_EXTENSION says.
#include "bake/mesh/mesh_loader.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  triview::fuzz::fuzz_budget();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = triview::fuzz::input_file(data, size, TRIVIEW_FUZZ_EXTENSION);
  triview::fuzz::refused_or_read([&] { triview::load_mesh(path); });
  return 0;
}
