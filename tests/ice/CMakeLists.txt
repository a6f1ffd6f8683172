# Unit tests of the ice module: one executable, every tests/ice/*_test.cpp (one file per
# source file of ice/src). CONFIGURE_DEPENDS picks up new test files without editing this.
file(GLOB ICE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(ice_tests ${ICE_TEST_SOURCES})
target_link_libraries(ice_tests PRIVATE icedem::ice GTest::gtest_main icedem_warnings)
# White-box tests of internal kernels (bond_kernel_test.cpp) include ice/src's private headers.
target_include_directories(ice_tests PRIVATE ${PROJECT_SOURCE_DIR}/ice/src)
gtest_discover_tests(ice_tests PROPERTIES LABELS unit)

# The thread team (ice/src/parallel.cpp) under ThreadSanitizer: parallel_test.cpp and the team
# alone, built with -fsanitize=thread (two files: the rest cannot mix with TSan, and the ASan
# build already adds its own sanitizers). Labelled unit, so the Release tests run it.
# Skipped, with a message, where a TSan program cannot run (kernels with more mmap randomisation
# than GCC 12's TSan supports).
if(NOT ICEDEM_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -fsanitize=thread)
  set(CMAKE_REQUIRED_LINK_OPTIONS -fsanitize=thread)
  check_cxx_source_runs("#include <thread>\nint main() { std::thread t([] {}); t.join(); }"
                        ICEDEM_TSAN_RUNS)
  unset(CMAKE_REQUIRED_FLAGS)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT ICEDEM_TSAN_RUNS)
    message(STATUS "ThreadSanitizer programs do not run here: the tsan.* tests are skipped")
  endif()
endif()
if(ICEDEM_TSAN_RUNS)
  add_executable(parallel_tsan_tests parallel_test.cpp ${PROJECT_SOURCE_DIR}/ice/src/parallel.cpp)
  target_include_directories(parallel_tsan_tests PRIVATE ${PROJECT_SOURCE_DIR}/ice/include)
  target_compile_options(parallel_tsan_tests PRIVATE -fsanitize=thread -O1 -g1)
  target_link_options(parallel_tsan_tests PRIVATE -fsanitize=thread)
  target_link_libraries(parallel_tsan_tests PRIVATE GTest::gtest_main Threads::Threads icedem_warnings)
  gtest_discover_tests(parallel_tsan_tests TEST_PREFIX "tsan." PROPERTIES LABELS unit
                       ENVIRONMENT "TSAN_OPTIONS=halt_on_error=1")
endif()
