// The scene reader (parse_scene): objects, crowds, cameras, every field.
#include <string>

#include "host/scene/scene.hpp"
#include "tests/fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  triview::fuzz::fuzz_budget();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  triview::fuzz::refused_or_read([&] { triview::parse_scene(text, "fuzz/scene.json"); });
  return 0;
}
