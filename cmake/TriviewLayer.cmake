# triview_layer(NAME FOLDERS folder... SOURCES file... [DEPENDS target...] [LIBRARIES target...])
#
# One static library per layer of the source tree. A layer's headers are reachable only
# through an include root of its own, build/layers/NAME, which holds links to the layer's
# folders: a target sees the roots of the layers it depends on and nothing else, so an
# `#include "host/render/..."` from host/core (against the layer order) fails to compile
# instead of quietly tying the layers together.
#   FOLDERS    source folders, relative to the project root, whose headers the layer owns
#   DEPENDS    the layers directly below it (their roots become visible to it and above)
#   LIBRARIES  outside libraries: PUBLIC when its headers name them, listed here either way
function(triview_layer name)
  cmake_parse_arguments(PARSE_ARGV 1 L "" "" "FOLDERS;SOURCES;DEPENDS;LIBRARIES;PRIVATE_LIBRARIES")
  add_library(${name} STATIC ${L_SOURCES})
  set(root ${PROJECT_BINARY_DIR}/layers/${name})
  foreach(folder IN LISTS L_FOLDERS)
    get_filename_component(parent ${root}/${folder} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    if(NOT IS_SYMLINK ${root}/${folder})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
    endif()
  endforeach()
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${root}>
                                            $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/kernels>)
  target_link_libraries(${name} PUBLIC ${L_DEPENDS} ${L_LIBRARIES} PRIVATE ${L_PRIVATE_LIBRARIES})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()
