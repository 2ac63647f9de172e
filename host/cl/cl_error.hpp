#pragma once
#include <string>

#include "host/cl/cl.hpp"

namespace triview {

// The symbolic name of an OpenCL status code, e.g. -5 -> "CL_OUT_OF_RESOURCES".
const char* cl_error_name(cl_int code);

// "clEnqueueNDRangeKernel failed: CL_INVALID_WORK_GROUP_SIZE (-54)".
std::string describe(const cl::Error& error);

}  // namespace triview
