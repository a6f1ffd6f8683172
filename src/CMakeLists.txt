# icedem_app: everything of the executable except main(), so tests can call runCli and the
# writers directly. One folder per part of the application (docs/architecture.md#src):
add_compile_options(${ICEDEM_SANITIZE_GLUE_OPTIONS})  # empty unless ICEDEM_SANITIZE (top level)
set(APP_SOURCES
    # cli/: the command line, one file per command (registered in cli/cli.cpp), logging
    cli/cli.cpp cli/cmd_bench.cpp cli/cmd_calibrate.cpp cli/cmd_check.cpp cli/cmd_hull.cpp
    cli/cmd_run.cpp cli/cmd_sweep.cpp cli/logging.cpp
    # case/: the case file's schema, defaults and parsing
    case/case_schema.cpp
    # sim/: one run: setup, the loop, motion, checkpoint, steady window, summary
    sim/simulation.cpp sim/checkpoint.cpp sim/steady.cpp sim/run_summary.cpp sim/ship_motion.cpp
    sim/ship_track.cpp sim/calibration_cache.cpp
    # io/: HDF5, the results writer and its XDMF, JSON helpers
    io/h5.cpp io/results_writer.cpp io/json_io.cpp io/hull_json.cpp io/durable_file.cpp
    # analysis/: empirical resistance formulas, panel statistics
    analysis/empirical.cpp analysis/panel_stats.cpp
    # sweep/: sweep files, planning, the manifest, the process runner, Slurm
    sweep/sweep.cpp sweep/runner.cpp)
list(TRANSFORM APP_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)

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
foreach(module ice ship coupling)
  if(TARGET icedem::${module})
    target_link_libraries(icedem_app PUBLIC icedem::${module})
  endif()
endforeach()
target_link_libraries(icedem_app
  PUBLIC Eigen3::Eigen CLI11::CLI11 tomlplusplus::tomlplusplus spdlog::spdlog fmt::fmt
         nlohmann_json::nlohmann_json hdf5::hdf5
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
