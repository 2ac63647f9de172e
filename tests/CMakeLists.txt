find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(triview_tests
  test_bake.cpp
  test_bake_cli.cpp
  test_cli.cpp
  test_edt.cpp
  test_edt_threads.cpp
  test_kernel_source.cpp
  test_program_cache.cpp
  test_scene.cpp
  test_trace.cpp
  test_main.cpp)
target_link_libraries(triview_tests PRIVATE triview_core GTest::gtest)
target_compile_definitions(triview_tests PRIVATE TRIVIEW_EXE="$<TARGET_FILE:triview>"
                                                 TRIVIEW_SHARED_MODELS="${PROJECT_SOURCE_DIR}/../shared/models")
add_dependencies(triview_tests triview)
set(test_environment "")
if(TRIVIEW_SANITIZE)
  # The driver's own leaks are suppressed; UBSan stops at the first error. Child triview
  # processes started by the CLI tests inherit both.
  set(test_environment
      "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0"
      "UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1")
endif()
gtest_discover_tests(triview_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "${test_environment}")
