# One test executable per module folder; each folder's CMakeLists.txt adds its own.
# Labels: "unit" for tests/<module>, "validation" for tests/validation (physics checks).
# ICEDEM_BUILD_VALIDATION=OFF (the asan preset) skips tests/validation, which CI's sanitizer
# pass does not run.
add_compile_options(${ICEDEM_SANITIZE_GLUE_OPTIONS})  # empty unless ICEDEM_SANITIZE (top level)
option(ICEDEM_BUILD_VALIDATION "Build the physics validation tests (tests/validation)" ON)
set(test_dirs ice ship coupling app)
if(ICEDEM_BUILD_VALIDATION)
  list(APPEND test_dirs validation)
endif()
foreach(dir ${test_dirs})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# Comments and documents cite the repository's own docs, never an outside note, an issue number
# or a commit hash, and every docs/ anchor they name exists (scripts/check_doc_refs.py). The
# self-test checks that the checker catches each kind of offence on a mutated copy of the tree.
add_test(NAME doc_references COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_doc_refs.py
                                     ${PROJECT_SOURCE_DIR})
add_test(NAME doc_references_self_test
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/scripts/check_doc_refs.py --self-test
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(doc_references doc_references_self_test PROPERTIES LABELS unit TIMEOUT 60)
