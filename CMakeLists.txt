cmake_minimum_required(VERSION 3.25)
project(triview VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: the tool is judged by its speed.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TRIVIEW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TRIVIEW_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra)
# GCC 12 at -O3 warns -Wrestrict on `"literal" + std::string&&`, a known false positive
# (GCC bug 105329, fixed in 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(TRIVIEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(OpenCL REQUIRED)
find_package(OpenCLHeaders REQUIRED)
find_package(OpenCLHeadersCpp REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json REQUIRED)
# OpenCV is a benchmark peer only; everything builds without it.
find_package(OpenCV QUIET COMPONENTS core imgproc)
find_package(embree 3 QUIET)

include(cmake/EmbedKernels.cmake)
file(GLOB TRIVIEW_KERNEL_FILES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/kernels/*.cl ${PROJECT_SOURCE_DIR}/kernels/*.h
     ${PROJECT_SOURCE_DIR}/kernels/*.glsl)
triview_embed_kernels(${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp ${TRIVIEW_KERNEL_FILES})

configure_file(host/version.hpp.in ${PROJECT_BINARY_DIR}/generated/version.hpp @ONLY)

add_library(triview_core STATIC
  bake/bake.cpp
  bake/billboard_atlas.cpp
  bake/billboard_command.cpp
  bake/commands.cpp
  bake/gltf_read.cpp
  bake/impostor_file.cpp
  bake/mesh.cpp
  bake/mesh_closure.cpp
  bake/mesh_loader.cpp
  bake/mesh_normals.cpp
  bake/procedural.cpp
  bake/skinned_model.cpp
  bake/walker.cpp
  bake/true_impostor.cpp
  bake/true_impostor_file.cpp
  host/atomic_file.cpp
  host/batch.cpp
  host/cl_context.cpp
  host/cl_devices.cpp
  host/cl_error.cpp
  host/compute_renderer.cpp
  host/crowd_assets.cpp
  host/crowd_render_command.cpp
  host/crowd_renderer.cpp
  host/crowd_scene.cpp
  host/demo.cpp
  host/edt.cpp
  host/frame_compare.cpp
  host/frame_readback.cpp
  host/framebuffer.cpp
  host/image_io.cpp
  host/kernel_source.cpp
  host/program_cache.cpp
  host/render_command.cpp
  host/scene.cpp
  host/scene_assets.cpp
  host/trace_assets.cpp
  host/tile_binning.cpp
  ${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp)
target_include_directories(triview_core PUBLIC
  ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/kernels ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(triview_core PUBLIC
  CL_HPP_ENABLE_EXCEPTIONS CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120)
target_link_libraries(triview_core PUBLIC OpenCL::OpenCL OpenCL::HeadersCpp OpenImageIO::OpenImageIO
                                          Threads::Threads glm::glm TinyGLTF::TinyGLTF assimp::assimp
                                          nlohmann_json::nlohmann_json)

add_library(triview_bench STATIC bench/bake_bench.cpp bench/bench_stats.cpp bench/crowd_bench.cpp bench/edt_bench.cpp
                               bench/kernel_ab_bench.cpp bench/raster_bench.cpp bench/trace_bench.cpp)
target_link_libraries(triview_bench PUBLIC triview_core)
if(OpenCV_FOUND)
  target_compile_definitions(triview_bench PRIVATE TRIVIEW_HAVE_OPENCV)
  target_link_libraries(triview_bench PRIVATE opencv_core opencv_imgproc)
  message(STATUS "OpenCV ${OpenCV_VERSION} found: `triview bench edt` compares against it")
else()
  message(STATUS "OpenCV not found: `triview bench edt` will run without its peer")
endif()

if(embree_FOUND)
  target_compile_definitions(triview_bench PRIVATE TRIVIEW_HAVE_EMBREE)
  target_link_libraries(triview_bench PRIVATE embree)
  message(STATUS "Embree ${embree_VERSION} found: `triview bench trace` compares against it")
else()
  message(STATUS "Embree not found: `triview bench trace` will run without its peer")
endif()

# The GL display layer and raster path. EGL and OSMesa are opened at run time (only their
# headers are needed here); GLFW, for `triview view`, is linked when found.
find_package(glfw3 3.3 QUIET)
add_library(triview_display STATIC
  display/compare_command.cpp
  display/frame_target.cpp
  display/gl_api.cpp
  display/gl_context.cpp
  display/gl_objects.cpp
  display/presenter.cpp
  display/gl_render_command.cpp
  display/hud_text.cpp
  display/raster_crowd.cpp
  display/raster_crowd_command.cpp
  display/raster_frame.cpp
  display/raster_geometry.cpp
  display/raster_threeview.cpp
  display/viewer.cpp)
target_link_libraries(triview_display PUBLIC triview_core ${CMAKE_DL_LIBS})
if(glfw3_FOUND)
  target_compile_definitions(triview_display PRIVATE TRIVIEW_HAVE_GLFW)
  target_link_libraries(triview_display PRIVATE glfw)
  message(STATUS "GLFW ${glfw3_VERSION} found: `triview view` opens windows")
else()
  message(STATUS "GLFW not found: `triview view` will say so")
endif()
target_link_libraries(triview_bench PUBLIC triview_display)

add_executable(triview host/main.cpp)
target_link_libraries(triview PRIVATE triview_core triview_display triview_bench CLI11::CLI11)

if(TRIVIEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
