file(GLOB ICE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Until the module has sources it is header-only (INTERFACE).
if(NOT ICE_SOURCES)
  add_library(ice INTERFACE)
  add_library(icedem::ice ALIAS ice)
  target_include_directories(ice INTERFACE include)
  target_link_libraries(ice INTERFACE Eigen3::Eigen)
  return()
endif()
add_library(ice STATIC ${ICE_SOURCES})
add_library(icedem::ice ALIAS ice)
target_include_directories(ice PUBLIC include)
target_link_libraries(ice PUBLIC Eigen3::Eigen PRIVATE OpenMP::OpenMP_CXX CGAL::CGAL icedem_warnings)
# bond_kernel.cpp: sqrt vectorises only without errno (same results, errno untouched);
# no FMA contraction in any clone or with ICEDEM_NATIVE, so every build gives the same bits.
# -Wno-psabi: its 32-byte lane vectors pass between inlined helpers of one file only.
set_source_files_properties(src/bond_kernel.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-ffp-contract=off;-Wno-psabi")
