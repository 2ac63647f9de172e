# Embeds the OpenCL sources of kernels/ into the binary, so that triview runs from any
# directory. Each file becomes one entry of a name -> text table (see host/cl/kernel_source.hpp),
# named by its path under `root`.
set(TRIVIEW_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/embed_kernels_script.cmake)

function(triview_embed_kernels output root)
  # A list cannot cross the command line intact; '|' never appears in a path we accept.
  string(REPLACE ";" "|" inputs "${ARGN}")
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${output} -DROOT=${root} "-DINPUTS=${inputs}" -P ${TRIVIEW_EMBED_SCRIPT}
    DEPENDS ${ARGN} ${TRIVIEW_EMBED_SCRIPT}
    COMMENT "Embedding OpenCL kernels"
    VERBATIM)
endfunction()
