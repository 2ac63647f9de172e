// The skinned-model loader and its posing (load_skinned_model, pose_cycle), .gltf or .glb.
#include "bake/mesh/skinned_model.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  triview::fuzz::fuzz_budget();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = triview::fuzz::input_file(data, size, TRIVIEW_FUZZ_EXTENSION);
  triview::fuzz::refused_or_read([&] {
    const triview::SkinnedModel model = triview::load_skinned_model(path.string());
    triview::pose_cycle(model, 3, 1.8f);
  });
  return 0;
}
