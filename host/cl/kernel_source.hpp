#pragma once
// OpenCL sources: embedded at build time, or read from the directory named by
// TRIVIEW_KERNEL_DIR while developing (edit a kernel, rerun, no rebuild).
#include <string>
#include <string_view>
#include <vector>

namespace triview {

struct EmbeddedKernel {
  const char* name;  // file name inside kernels/, e.g. "bake/edt.cl"
  const char* text;
};

// The table generated from kernels/ (see cmake/embed_kernels_script.cmake).
const std::vector<EmbeddedKernel>& embedded_kernels();

// The source of `name` with every `#include "file"` replaced by that file's text (each file
// once), so the OpenCL compiler never needs a search path. Throws RuntimeError when a file
// is missing.
std::string kernel_source(std::string_view name);

}  // namespace triview
