// The file readers of the bake: 3-view impostors, True Impostors and billboard atlases, one
// target each as TRIVIEW_FUZZ_READER says.
#include "bake/billboard_atlas.hpp"
#include "bake/impostor_file.hpp"
#include "bake/true_impostor_file.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  triview::fuzz::fuzz_budget();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = triview::fuzz::input_file(data, size, TRIVIEW_FUZZ_EXTENSION);
  triview::fuzz::refused_or_read([&] {
#if TRIVIEW_FUZZ_READER == 0
    triview::read_impostor(path);
#elif TRIVIEW_FUZZ_READER == 1
    (void)triview::is_true_impostor_file(path);
    triview::read_true_impostor(path);
#else
    triview::read_billboard_atlas(path);
#endif
  });
  return 0;
}
