find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(triview_tests
  test_bake.cpp
  test_bake_cli.cpp
  test_cli.cpp
  test_crowd.cpp
  test_crowd_cli.cpp
  test_crowd_raster.cpp
  test_batch.cpp
  test_edt.cpp
  test_edt_threads.cpp
  test_gl.cpp
  test_gl_cli.cpp
  test_input_file.cpp
  test_kernel_source.cpp
  test_mesh_hostile.cpp
  test_program_cache.cpp
  test_scene.cpp
  test_threeview_bins.cpp
  test_trace.cpp
  test_true_impostor.cpp
  test_view.cpp
  trace_support.cpp
  test_main.cpp)
target_link_libraries(triview_tests PRIVATE triview_cli GTest::gtest)
target_include_directories(triview_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(triview_tests PRIVATE TRIVIEW_EXE="$<TARGET_FILE:triview>"
                                                 TRIVIEW_SHARED_MODELS="${PROJECT_SOURCE_DIR}/../shared/models"
                                                 TRIVIEW_SCENES="${PROJECT_SOURCE_DIR}/scenes")
add_dependencies(triview_tests triview)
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
gtest_discover_tests(triview_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${test_environment}")
