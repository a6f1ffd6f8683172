# icedem_app: everything of the executable except main(), so tests can call runCli and the
# writers directly. A CONFIGURE_DEPENDS glob picks up new src/*.cpp (e.g. src/cmd_run.cpp).
add_compile_options(${ICEDEM_SANITIZE_GLUE_OPTIONS})  # empty unless ICEDEM_SANITIZE (top level)
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)

configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/version.hpp @ONLY)
# The commit is read at every build, not only at configure time (results.h5, summary.json and
# checkpoints record it): src/git_commit.cmake rewrites generated/git_commit.cpp when it changed.
set(GIT_COMMIT_CPP ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.cpp)
set(GIT_COMMIT_SCRIPT ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${GIT_COMMIT_CPP}
                      -P ${CMAKE_CURRENT_SOURCE_DIR}/git_commit.cmake)
execute_process(COMMAND ${GIT_COMMIT_SCRIPT})
add_custom_target(icedem_git_commit COMMAND ${GIT_COMMIT_SCRIPT} BYPRODUCTS ${GIT_COMMIT_CPP}
                  VERBATIM)

add_library(icedem_app STATIC ${APP_SOURCES} ${GIT_COMMIT_CPP})
add_dependencies(icedem_app icedem_git_commit)
# The source tree's assets/ (default case of `icedem bench`, tests).
target_compile_definitions(icedem_app PUBLIC ICEDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(icedem_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                             ${CMAKE_CURRENT_BINARY_DIR}/generated)
# One ICEDEM_HAS_CMD_<NAME> per src/cmd_<name>.cpp: cli.cpp registers exactly those commands.
foreach(src ${APP_SOURCES})
  get_filename_component(stem ${src} NAME_WE)
  if(stem MATCHES "^cmd_(.+)$")
    string(TOUPPER ${CMAKE_MATCH_1} cmd)
    target_compile_definitions(icedem_app PRIVATE ICEDEM_HAS_CMD_${cmd}=1)
  endif()
endforeach()
foreach(module ice ship coupling)
  if(TARGET icedem::${module})
    target_link_libraries(icedem_app PUBLIC icedem::${module})
  endif()
endforeach()
target_link_libraries(icedem_app
  PUBLIC Eigen3::Eigen CLI11::CLI11 tomlplusplus::tomlplusplus spdlog::spdlog fmt::fmt
         nlohmann_json::nlohmann_json hdf5::hdf5 OpenMP::OpenMP_CXX
  PRIVATE icedem_warnings)

add_executable(icedem main.cpp)
target_link_libraries(icedem PRIVATE icedem_app icedem_warnings)
set_target_properties(icedem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# docs/case-reference.md is generated from the schema in case_schema.cpp:
#   cmake --build <build> --target case-reference
add_executable(icedem_case_doc tools/case_doc.cpp)
target_link_libraries(icedem_case_doc PRIVATE icedem_app icedem_warnings)
add_custom_target(case-reference
  COMMAND icedem_case_doc ${PROJECT_SOURCE_DIR}/docs/case-reference.md
  DEPENDS icedem_case_doc
  COMMENT "Regenerating docs/case-reference.md from the case schema" VERBATIM)
