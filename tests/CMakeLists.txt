find_package(GTest REQUIRED)
include(GoogleTest)

# What every test executable shares: the entry point, one OpenCL context for the whole run,
# the oracles and helpers of test_support.hpp and trace_support.hpp, and where the tests find
# the triview binary, the shared models and the example scenes.
add_library(triview_test_support STATIC impostor_fixtures.cpp test_main.cpp test_support.cpp trace_support.cpp)
target_link_libraries(triview_test_support PUBLIC triview_cli GTest::gtest)
target_include_directories(triview_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(triview_test_support PUBLIC TRIVIEW_EXE="$<TARGET_FILE:triview>"
                                                       TRIVIEW_SHARED_MODELS="${PROJECT_SOURCE_DIR}/../shared/models"
                                                       TRIVIEW_SCENES="${PROJECT_SOURCE_DIR}/scenes"
                                                       TRIVIEW_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")

set(test_environment "")
if(TRIVIEW_SANITIZE)
  # UBSan stops at the first error. Leak checking is off: LeakSanitizer's stop-the-world
  # tracer can crash at exit while PoCL's worker threads wind down (seen under load), and a
  # flaky suite is worse than none; the code owns its memory through RAII throughout. Child
  # triview processes started by the CLI tests inherit these settings.
  set(test_environment
      "ASAN_OPTIONS=detect_leaks=0"
      "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endif()

# triview_test_group(NAME LABEL SOURCES file...)
#
# One test executable for one part of the code, its tests discovered one by one (Suite.Name)
# and labelled LABEL, so that `ctest -L LABEL` runs that part. The tests of a *Cli suite run
# the triview binary: they are labelled cli as well (tests/label_cli_tests.cmake, run by
# ctest after the discovered tests are read), so that `ctest -L cli` runs every one of them.
function(triview_test_group name label)
  cmake_parse_arguments(PARSE_ARGV 2 G "" "" "SOURCES")
  add_executable(${name} ${G_SOURCES})
  target_link_libraries(${name} PRIVATE triview_test_support)
  add_dependencies(${name} triview)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS
                       PROPERTIES TIMEOUT 600 LABELS ${label} ENVIRONMENT "${test_environment}")
  set(script ${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake)
  file(CONFIGURE OUTPUT ${script} CONTENT [[
set(TRIVIEW_LABEL_TESTS "${@name@_TESTS}")
set(TRIVIEW_LABEL "@label@")
include("@CMAKE_CURRENT_SOURCE_DIR@/label_cli_tests.cmake")
]] @ONLY)
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${script})
endfunction()

triview_test_group(triview_tests_unit unit SOURCES
  test_batch.cpp test_device_parameters.cpp test_kernel_source.cpp test_program_cache.cpp test_scene.cpp)
triview_test_group(triview_tests_cli cli SOURCES test_cli.cpp test_memory_limit.cpp)
triview_test_group(triview_tests_inputs inputs SOURCES test_input_file.cpp test_mesh_hostile.cpp
  test_ply_reader.cpp catalog_files.cpp test_catalog.cpp)
# Assimp is the PLY reader's reference. tinygltf goes first: Assimp pulls in libdraco, which
# exports its own, different tinygltf, and the first library to define a symbol wins.
target_link_libraries(triview_tests_inputs PRIVATE TinyGLTF::TinyGLTF assimp::assimp)
triview_test_group(triview_tests_edt edt SOURCES test_edt.cpp test_edt_threads.cpp)
triview_test_group(triview_tests_bake bake SOURCES test_bake.cpp test_bake_cli.cpp test_occlusion.cpp)
triview_test_group(triview_tests_trace trace SOURCES test_trace.cpp test_true_impostor.cpp test_threeview_bins.cpp)
triview_test_group(triview_tests_crowd crowd SOURCES
  crowd_support.cpp test_billboard_atlas.cpp test_crowd_walk.cpp test_compute_crowd.cpp test_crowd_cli.cpp
  test_crowd_device_assets.cpp test_crowd_passes.cpp test_crowd_raster.cpp test_crowd_crossfade.cpp test_crowd_scale.cpp test_crowd_scene.cpp
  test_skinned_model.cpp)
triview_test_group(triview_tests_layers layers SOURCES test_layered_scene.cpp test_crossfade.cpp)
triview_test_group(triview_tests_gl gl SOURCES test_gl.cpp test_gl_cli.cpp test_view.cpp)
triview_test_group(triview_tests_study study SOURCES test_flip.cpp test_frame_metrics.cpp test_study.cpp
  test_study_cli.cpp)

# Every kernel compiled offline for GPU targets by clang's OpenCL C front end, in the variants
# the host builds (scripts/compile-kernels-offline.sh): skipped where there is no clang.
add_test(NAME Kernels.CompileOfflineForGpuTargets COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/compile-kernels-offline.sh)
set_tests_properties(Kernels.CompileOfflineForGpuTargets PROPERTIES LABELS kernels TIMEOUT 1200 SKIP_RETURN_CODE 77)

# The installed package, as a program outside the tree sees it: installs this build into
# build/install-test, then configures, builds and runs tests/install_consumer against that
# prefix alone. Under the sanitizers the consumer is compiled with them too (the installed
# library asks for them at link time).
set(consumer_flags "")
if(TRIVIEW_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined")
endif()
add_test(NAME Install.ConsumerFindsBakesAndRenders
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DPREFIX=${PROJECT_BINARY_DIR}/install-test
                 -DCONSUMER_BUILD=${PROJECT_BINARY_DIR}/install-consumer -DGENERATOR=${CMAKE_GENERATOR}
                 -DCXX=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=${CMAKE_BUILD_TYPE} -DCXX_FLAGS=${consumer_flags}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_consumer/run.cmake)
set_tests_properties(Install.ConsumerFindsBakesAndRenders
                     PROPERTIES LABELS install TIMEOUT 600 ENVIRONMENT "${test_environment}")

# Batch rendering under Slurm: the script starts its own MUNGE and Slurm daemons (exit 77, a
# skip, without slurm-wlm and munge) and uses both cores, so it runs alone. Not under the
# sanitizers: what it adds is the scheduler (the batch code runs sanitized in test_batch.cpp
# and the CLI tests), and sanitized 4K frames would add minutes to CI.
if(NOT TRIVIEW_SANITIZE)
  add_test(NAME Slurm.JobArrayEqualsLocalRunAndResumes
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm_test.sh $<TARGET_FILE:triview> ${PROJECT_SOURCE_DIR})
  set_tests_properties(Slurm.JobArrayEqualsLocalRunAndResumes
                       PROPERTIES LABELS "slurm;cli" SKIP_RETURN_CODE 77 TIMEOUT 900 RUN_SERIAL TRUE)
endif()
