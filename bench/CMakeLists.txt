# Google Benchmark micro-benchmarks (built when ICEDEM_BUILD_BENCH). Run in Release:
#   build/bench/ice_sheet_bench --benchmark_counters_tabular=true
add_executable(ice_sheet_bench ice_sheet_bench.cpp)
target_link_libraries(ice_sheet_bench PRIVATE icedem::ice benchmark::benchmark icedem_warnings)
# BM_Bonds times the internal bond kernel (ice/src/bond_kernel.hpp).
target_include_directories(ice_sheet_bench PRIVATE ${PROJECT_SOURCE_DIR}/ice/src)

# Other modules' benchmarks: an owner may add bench/<module>.cmake (included here).
file(GLOB ICEDEM_BENCH_PARTS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(part ${ICEDEM_BENCH_PARTS})
  include(${part})
endforeach()
# The coupling benchmark until it has its own bench/coupling.cmake.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/coupling_bench.cpp
   AND NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/coupling.cmake AND TARGET icedem::coupling)
  add_executable(coupling_bench coupling_bench.cpp)
  target_include_directories(coupling_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/coupling)
  target_link_libraries(coupling_bench PRIVATE icedem::coupling benchmark::benchmark icedem_warnings)
endif()
