# Coupling validation: analytic plate / edge / vertex / crease contacts, Newton's
# third law, brute-force oracle, drop / slide / stick dynamics.
add_executable(coupling_validation
  ${CMAKE_CURRENT_LIST_DIR}/coupling_plate_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/coupling_features_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/coupling_dynamics_test.cpp
  ${CMAKE_CURRENT_LIST_DIR}/coupling_free_ship_test.cpp)
target_include_directories(coupling_validation PRIVATE ${CMAKE_CURRENT_LIST_DIR}/../coupling)
target_link_libraries(coupling_validation PRIVATE icedem::coupling GTest::gtest_main icedem_warnings)
gtest_discover_tests(coupling_validation PROPERTIES LABELS validation)
