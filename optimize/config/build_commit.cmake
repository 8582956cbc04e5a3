# Writes OUT (a C++ source defining orthocast_build_commit()) from `git describe` of SOURCE_DIR at build time,
# touching it only when the text changes, so that every build names the commit it was built from.
execute_process(COMMAND git -C "${SOURCE_DIR}" rev-parse --short=12 HEAD OUTPUT_VARIABLE commit
                OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE status)
if(NOT status EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown (not built from a git checkout)")
else()
  execute_process(COMMAND git -C "${SOURCE_DIR}" status --porcelain --untracked-files=no OUTPUT_VARIABLE dirty
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(NOT dirty STREQUAL "")
    set(commit "${commit} with uncommitted changes")
  endif()
endif()
set(text "// Generated at build time by optimize/config/build_commit.cmake.\nnamespace orthocast::optimize {\nconst char* orthocast_build_commit() { return \"${commit}\"; }\n}  // namespace orthocast::optimize\n")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
