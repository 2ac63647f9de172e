#pragma once
// The one place the OpenCL C++ bindings are included, so every file sees the same settings
// (exceptions on, OpenCL 1.2 as both target and minimum; set in CMakeLists.txt).
#include <CL/opencl.hpp>
