# Unit tests of the ice module: one executable, every tests/ice/*_test.cpp (one file per
# source file of ice/src). CONFIGURE_DEPENDS picks up new test files without editing this.
file(GLOB ICE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(ice_tests ${ICE_TEST_SOURCES})
target_link_libraries(ice_tests PRIVATE icedem::ice GTest::gtest_main icedem_warnings)
# White-box tests of internal kernels (bond_kernel_test.cpp) include ice/src's private headers.
target_include_directories(ice_tests PRIVATE ${PROJECT_SOURCE_DIR}/ice/src)
gtest_discover_tests(ice_tests PROPERTIES LABELS unit)
