# Unit tests of src/ (the icedem_app library): one executable from every tests/app/*_test.cpp
# (CONFIGURE_DEPENDS picks up new files), except the Bullet precision check, which links
# Bullet's double-precision build on its own (no Bullet anywhere else in src/).
file(GLOB APP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(REMOVE_ITEM APP_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/bullet_precision_test.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/alloc_test.cpp)
add_executable(app_tests ${APP_TEST_SOURCES})
target_link_libraries(app_tests PRIVATE icedem_app GTest::gtest_main icedem_warnings)
target_compile_definitions(app_tests PRIVATE ICEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            ICEDEM_BINARY="$<TARGET_FILE:icedem>")
add_dependencies(app_tests icedem)
gtest_discover_tests(app_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

# Zero allocations per step: its own binary, since it replaces the global operator new.
add_executable(alloc_tests alloc_test.cpp)
target_link_libraries(alloc_tests PRIVATE icedem_app GTest::gtest_main icedem_warnings)
target_compile_definitions(alloc_tests PRIVATE ICEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(alloc_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)

add_executable(bullet_precision_tests bullet_precision_test.cpp)
target_link_libraries(bullet_precision_tests PRIVATE PkgConfig::BULLET64 GTest::gtest_main icedem_warnings)
gtest_discover_tests(bullet_precision_tests PROPERTIES LABELS unit)

# scripts/plot_run.py on a synthetic run (Debian's python3 has numpy/h5py/matplotlib).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py AND EXISTS ${PROJECT_SOURCE_DIR}/scripts/plot_run.py)
  add_test(NAME plot_run COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_test.py
                                 ${PROJECT_SOURCE_DIR}/scripts/plot_run.py)
  set_tests_properties(plot_run PROPERTIES LABELS unit TIMEOUT 120)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs_test.py AND EXISTS ${PROJECT_SOURCE_DIR}/scripts/compare_runs.py)
  add_test(NAME compare_runs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/compare_runs_test.py
                                     ${PROJECT_SOURCE_DIR}/scripts/compare_runs.py)
  set_tests_properties(compare_runs PROPERTIES LABELS unit TIMEOUT 120)
endif()
