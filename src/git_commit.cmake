# Writes OUTPUT (generated/git_commit.cpp) with the commit of SOURCE_DIR, run at every build by
# the icedem_git_commit target; file(CONFIGURE) leaves the file untouched when nothing changed,
# so only a new commit (or a change of the dirty state) recompiles that one file.
set(commit unknown)
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} describe --always --dirty --abbrev=12
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE
                  RESULT_VARIABLE rc ERROR_QUIET)
  if(rc EQUAL 0 AND out)
    set(commit ${out})
  endif()
endif()
file(CONFIGURE OUTPUT ${OUTPUT} CONTENT [[// Generated at build time by src/git_commit.cmake; do not edit.
#include "version.hpp"

namespace icedem::app {
const std::string_view git_commit = "@commit@";
}  // namespace icedem::app
]] @ONLY)
