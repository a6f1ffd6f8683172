# Physical budget checks of a whole run (issue 9, point 6): particle count, ice mass and the
# bond budget conserved, no NaN anywhere in the output. Seconds.
add_executable(budget_validation ${CMAKE_CURRENT_LIST_DIR}/budget_test.cpp)
target_link_libraries(budget_validation PRIVATE icedem_app GTest::gtest_main icedem_warnings)
gtest_discover_tests(budget_validation PROPERTIES LABELS validation DISCOVERY_TIMEOUT 60)
