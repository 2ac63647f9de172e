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
option(TRIVIEW_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; see scripts/fuzz.sh)" OFF)
option(TRIVIEW_WERROR "Treat compiler warnings as errors (on in CI)" OFF)

add_compile_options(-Wall -Wextra)
set(CMAKE_COMPILE_WARNING_AS_ERROR ${TRIVIEW_WERROR})
# GCC 12 at -O3 warns -Wrestrict on `"literal" + std::string&&`, a known false positive
# (GCC bug 105329, fixed in 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(TRIVIEW_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # GCC (12, at least) under the sanitizers warns -Wmaybe-uninitialized inside libstdc++'s
  # <regex> (the std::function of a moved NFA state), a false positive that -Werror would make
  # fatal. The plain build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    add_compile_options(-Wno-maybe-uninitialized)
  endif()
endif()
if(TRIVIEW_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TRIVIEW_FUZZ needs clang (libFuzzer): configure with CXX=clang++")
  endif()
  # Every library instrumented for coverage and checked by ASan and UBSan; the fuzz targets
  # alone link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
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
# stb_image (Debian's libstb): glTF image headers are read for their size before decoding.
find_library(STB_LIBRARY stb REQUIRED)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)
# OpenCV is a benchmark peer only; everything builds without it.
find_package(OpenCV QUIET COMPONENTS core imgproc)
find_package(embree 3 QUIET)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(cmake/EmbedKernels.cmake)
include(cmake/TriviewLayer.cmake)
file(GLOB_RECURSE TRIVIEW_KERNEL_FILES CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/kernels/*.cl ${PROJECT_SOURCE_DIR}/kernels/*.h
     ${PROJECT_SOURCE_DIR}/kernels/*.glsl)
triview_embed_kernels(${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp ${PROJECT_SOURCE_DIR}/kernels
                      ${TRIVIEW_KERNEL_FILES})

configure_file(host/core/version.hpp.in ${PROJECT_BINARY_DIR}/generated/version.hpp @ONLY)

# The layers, lowest first: core <- cl <- mesh <- bake <- scene <- render <- gl <- display <-
# bench, study <- cli. Each folder's README.md says what it holds.
triview_layer(triview_core FOLDERS host/core
  SOURCES host/core/atomic_file.cpp host/core/frame_compare.cpp host/core/framebuffer.cpp
          host/core/image_header.cpp host/core/image_io.cpp host/core/input_file.cpp host/core/memory_budget.cpp host/core/memory_size.cpp
          host/core/strprintf.cpp
  LIBRARIES glm::glm Threads::Threads PRIVATE_LIBRARIES OpenImageIO::OpenImageIO)

triview_layer(triview_cl FOLDERS host/cl
  SOURCES host/cl/cl_context.cpp host/cl/cl_devices.cpp host/cl/cl_error.cpp host/cl/device_parameters.cpp host/cl/kernel_source.cpp
          host/cl/program_cache.cpp ${PROJECT_BINARY_DIR}/generated/embedded_kernels.cpp
  DEPENDS triview_core LIBRARIES OpenCL::OpenCL OpenCL::HeadersCpp)
# How the OpenCL C++ bindings are compiled, here and in every program using the installed library.
set(TRIVIEW_CL_DEFINITIONS CL_HPP_ENABLE_EXCEPTIONS CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120)
target_compile_definitions(triview_cl PUBLIC ${TRIVIEW_CL_DEFINITIONS})

# tinygltf before Assimp: Assimp brings libdraco, which exports a tinygltf of its own, and the
# first library on the link line to define a symbol is the one every caller gets.
triview_layer(triview_mesh FOLDERS bake/mesh
  SOURCES bake/mesh/asset_folder.cpp bake/mesh/gltf_read.cpp bake/mesh/mesh.cpp bake/mesh/mesh_bvh.cpp bake/mesh/mesh_closure.cpp
          bake/mesh/mesh_loader.cpp bake/mesh/mesh_normals.cpp bake/mesh/ply_reader.cpp bake/mesh/procedural.cpp bake/mesh/skinned_model.cpp
          bake/mesh/walker.cpp
  DEPENDS triview_core PRIVATE_LIBRARIES TinyGLTF::TinyGLTF assimp::assimp ${STB_LIBRARY})
target_include_directories(triview_mesh PRIVATE ${STB_INCLUDE_DIR})

triview_layer(triview_bake FOLDERS bake
  SOURCES bake/bake.cpp bake/billboard_atlas.cpp bake/edt.cpp bake/impostor_file.cpp bake/occlusion.cpp bake/true_impostor.cpp
          bake/true_impostor_file.cpp
  DEPENDS triview_mesh triview_cl PRIVATE_LIBRARIES OpenImageIO::OpenImageIO)

triview_layer(triview_scene FOLDERS host/scene
  SOURCES host/scene/builtin_scenes.cpp host/scene/crowd_assets.cpp host/scene/crowd_scene.cpp host/scene/scene.cpp
          host/scene/scene_assets.cpp host/scene/scene_json.cpp host/scene/trace_assets.cpp
  DEPENDS triview_bake LIBRARIES nlohmann_json::nlohmann_json)

triview_layer(triview_render FOLDERS host/render
  SOURCES host/render/batch.cpp host/render/compute_crowd.cpp host/render/compute_threeview.cpp
          host/render/object_lod.cpp
          host/render/crowd_device_assets.cpp host/render/crowd_passes.cpp host/render/frame_readback.cpp
          host/render/flip_metric.cpp host/render/iteration_stats.cpp host/render/layered_renderer.cpp
          host/render/renderer.cpp
  DEPENDS triview_scene)

# The GL display layer and raster path. EGL and OSMesa are opened at run time (only their
# headers are needed here); GLFW, for `triview view`, is linked when found.
find_package(glfw3 3.3 QUIET)
triview_layer(triview_gl FOLDERS display/gl
  SOURCES display/gl/frame_target.cpp display/gl/gl_api.cpp display/gl/gl_context.cpp
          display/gl/gl_objects.cpp display/gl/hud_text.cpp display/gl/presenter.cpp
  DEPENDS triview_cl PRIVATE_LIBRARIES ${CMAKE_DL_LIBS})

triview_layer(triview_display FOLDERS display
  SOURCES display/raster/raster_crowd.cpp display/raster/raster_frame.cpp display/raster/raster_geometry.cpp
          display/raster/raster_threeview.cpp display/renderers.cpp display/viewer.cpp
  DEPENDS triview_render triview_gl)
if(glfw3_FOUND)
  target_compile_definitions(triview_display PRIVATE TRIVIEW_HAVE_GLFW)
  target_link_libraries(triview_display PRIVATE glfw)
  message(STATUS "GLFW ${glfw3_VERSION} found: `triview view` opens windows")
else()
  message(STATUS "GLFW not found: `triview view` will say so")
endif()

triview_layer(triview_bench FOLDERS bench
  SOURCES bench/bake_bench.cpp bench/bench_stats.cpp bench/crowd_bench.cpp bench/edt_bench.cpp
          bench/embree_peer.cpp bench/fetch_step_bench.cpp bench/field_bench.cpp
          bench/kernel_ab_bench.cpp bench/raster_bench.cpp bench/trace_bench.cpp
  DEPENDS triview_display)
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

# What accuracy costs in time: the settings a scene is swept over, each measured against the
# ground truth (`triview study`), the Pareto front, the report.
triview_layer(triview_study FOLDERS host/study
  SOURCES host/study/error_budget.cpp host/study/ground_truth.cpp host/study/pareto.cpp host/study/study_report.cpp host/study/study_run.cpp
          host/study/study_setting.cpp host/study/study_table.cpp
  DEPENDS triview_display)

# The plot script, built into the binary so that `triview study --plot` runs from anywhere.
file(READ ${PROJECT_SOURCE_DIR}/scripts/study-plot.py TRIVIEW_STUDY_PLOT_SCRIPT)
configure_file(cmake/study_plot_script.hpp.in ${PROJECT_BINARY_DIR}/generated/study_plot_script.hpp @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scripts/study-plot.py)

# The commands: everything that parses flags or prints for a person.
triview_layer(triview_cli FOLDERS host/cli
  SOURCES host/cli/bake_command.cpp host/cli/bench_command.cpp host/cli/cli_context.cpp
          host/cli/compare_command.cpp host/cli/demo_command.cpp host/cli/devices_command.cpp
          host/cli/effects_table.cpp host/cli/frame_stats.cpp host/cli/info_command.cpp host/cli/render_command.cpp
          host/cli/study_command.cpp host/cli/view_command.cpp
  DEPENDS triview_bench triview_study LIBRARIES CLI11::CLI11)
target_include_directories(triview_cli PUBLIC ${PROJECT_BINARY_DIR}/generated)

add_executable(triview host/cli/main.cpp)
target_link_libraries(triview PRIVATE triview_cli)

# The installed library, triview::triview: one shared library holding every layer the public
# headers reach (core to display), linked with their outside libraries, so that a program
# needs only OpenCL and glm besides it. The layers' objects are its sources; linking the
# layers as well brings their outside libraries (their archives add nothing, every symbol in
# them being defined already). bench and cli stay in the `triview` executable.
set(TRIVIEW_LIBRARY_LAYERS triview_core triview_cl triview_mesh triview_bake triview_scene triview_render
                           triview_gl triview_display)
add_library(triview_library SHARED)
foreach(layer IN LISTS TRIVIEW_LIBRARY_LAYERS)
  target_sources(triview_library PRIVATE $<TARGET_OBJECTS:${layer}>)
endforeach()
target_link_libraries(triview_library PRIVATE triview_display
                                      INTERFACE OpenCL::OpenCL OpenCL::HeadersCpp glm::glm)
target_link_options(triview_library PRIVATE LINKER:--no-undefined)
target_compile_definitions(triview_library INTERFACE ${TRIVIEW_CL_DEFINITIONS})
target_compile_features(triview_library INTERFACE cxx_std_20)
target_include_directories(triview_library INTERFACE
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/triview>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/triview/kernels>)
if(TRIVIEW_SANITIZE)
  # A program loading a sanitized library must start with the sanitizers' runtime.
  target_link_options(triview_library INTERFACE -fsanitize=address,undefined)
endif()
set_target_properties(triview_library PROPERTIES OUTPUT_NAME triview EXPORT_NAME triview
                                                 VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})

# The public headers: the scene, the renderer and its factory, the bake, the impostor and
# atlas files, the mesh loaders, the framebuffer, the devices, and every header those
# include, each under include/triview at its path in the tree (kernel headers under
# include/triview/kernels). The install test compiles a program against them alone.
set(TRIVIEW_PUBLIC_HEADERS
  bake/bake.hpp bake/billboard_atlas.hpp bake/impostor.hpp bake/impostor_file.hpp bake/true_impostor.hpp
  bake/mesh/mesh.hpp bake/mesh/mesh_loader.hpp bake/mesh/procedural.hpp
  display/renderers.hpp display/gl/gl_context.hpp
  host/cl/cl.hpp host/cl/cl_context.hpp host/cl/cl_devices.hpp host/cl/device_parameters.hpp host/cl/program_cache.hpp
  host/core/errors.hpp host/core/framebuffer.hpp host/core/outputs.hpp
  host/render/crowd_passes.hpp host/render/renderer.hpp
  host/scene/crowd_assets.hpp host/scene/crowd_scene.hpp host/scene/scene.hpp host/scene/trace_assets.hpp
  kernels/bake/bake_shared.h kernels/crowd/crowd_character.h kernels/crowd/crowd_shared.h
  kernels/threeview/trace_shared.h)
foreach(header IN LISTS TRIVIEW_PUBLIC_HEADERS)
  get_filename_component(folder ${header} DIRECTORY)
  install(FILES ${header} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/triview/${folder})
endforeach()

install(TARGETS triview RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS triview_library EXPORT triviewTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
set(TRIVIEW_CONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/triview)
install(EXPORT triviewTargets NAMESPACE triview:: DESTINATION ${TRIVIEW_CONFIG_DIR})
configure_package_config_file(cmake/triviewConfig.cmake.in ${PROJECT_BINARY_DIR}/triviewConfig.cmake
                              INSTALL_DESTINATION ${TRIVIEW_CONFIG_DIR})
# 0.x: a new minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/triviewConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/triviewConfig.cmake ${PROJECT_BINARY_DIR}/triviewConfigVersion.cmake
        DESTINATION ${TRIVIEW_CONFIG_DIR})

if(TRIVIEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TRIVIEW_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
