# Ice solver validation: analytic references with stated tolerances. One
# executable from every tests/validation/ice_*_test.cpp; label "validation".
file(GLOB ICE_VALIDATION_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/ice_*_test.cpp)
add_executable(ice_validation ${ICE_VALIDATION_SOURCES})
target_link_libraries(ice_validation PRIVATE icedem::ice GTest::gtest_main icedem_warnings)
gtest_discover_tests(ice_validation PROPERTIES LABELS validation)
