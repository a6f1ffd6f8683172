file(GLOB COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# Until the module has sources it is header-only (INTERFACE).
if(NOT COUPLING_SOURCES)
  add_library(coupling INTERFACE)
  add_library(icedem::coupling ALIAS coupling)
  target_include_directories(coupling INTERFACE include)
  target_link_libraries(coupling INTERFACE Eigen3::Eigen icedem::ice icedem::ship)
  return()
endif()
add_library(coupling STATIC ${COUPLING_SOURCES})
add_library(icedem::coupling ALIAS coupling)
target_include_directories(coupling PUBLIC include)
# Bullet stays PRIVATE: no Bullet type appears in coupling's public headers (docs/architecture.md).
target_link_libraries(coupling PUBLIC icedem::ice icedem::ship
                      PRIVATE PkgConfig::BULLET64 icedem_warnings)
