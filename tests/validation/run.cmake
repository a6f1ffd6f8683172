# End-to-end physics checks of `icedem run`: golden regression, symmetry,
# thickness ordering. Regenerate the golden file with ICEDEM_REGENERATE_GOLDEN=1.
add_executable(run_validation ${CMAKE_CURRENT_LIST_DIR}/run_validation_test.cpp)
target_link_libraries(run_validation PRIVATE icedem_app GTest::gtest_main icedem_warnings)
target_compile_definitions(run_validation PRIVATE ICEDEM_GOLDEN_DIR="${PROJECT_SOURCE_DIR}/tests/golden")
gtest_discover_tests(run_validation PROPERTIES LABELS validation DISCOVERY_TIMEOUT 60)
