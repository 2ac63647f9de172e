# Run as `cmake -DOUTPUT=file.cpp -DROOT=kernels -DINPUTS=a.cl;b.h -P embed_kernels_script.cmake`.
# Each file is named by its path under ROOT ("crowd/crowd_lod.cl"), as kernels include it.
string(REPLACE "|" ";" INPUTS "${INPUTS}")
set(body "")
foreach(input IN LISTS INPUTS)
  file(RELATIVE_PATH name ${ROOT} ${input})
  file(READ ${input} text)
  string(FIND "${text}" ")TRIVIEW_KERNEL\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${input} contains the raw-string delimiter used for embedding")
  endif()
  string(APPEND body "    {\"${name}\", R\"TRIVIEW_KERNEL(${text})TRIVIEW_KERNEL\"},\n")
endforeach()
set(content "// Generated from kernels/ by cmake/embed_kernels_script.cmake: do not edit.
#include \"host/cl/kernel_source.hpp\"

namespace triview {

const std::vector<EmbeddedKernel>& embedded_kernels() {
  static const std::vector<EmbeddedKernel> table = {
${body}  };
  return table;
}

}  // namespace triview
")
# Only touch the file when it changes, so an unrelated reconfigure rebuilds nothing.
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
  if(old STREQUAL content)
    return()
  endif()
endif()
file(WRITE ${OUTPUT} "${content}")
