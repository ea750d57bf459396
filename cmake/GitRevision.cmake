# Writes OUTPUT, the definition of armctl::kGitRevision: `git describe --always --dirty` of
# SOURCE_DIR ("unknown" outside a git checkout). Run at every build (the armctl_git_revision
# target), so a summary.json names the sources it was built from, not those of the last
# configure; the file is rewritten only when the revision changes, so an unchanged tree
# recompiles nothing.
execute_process(COMMAND git describe --always --dirty --abbrev=12
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE _revision OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE _status ERROR_QUIET)
if(NOT _status EQUAL 0 OR NOT _revision)
  set(_revision "unknown")
endif()
set(_text "// Generated at build time by cmake/GitRevision.cmake.\n#include \"armctl/version.hpp\"\n\nnamespace armctl {\nconst char* const kGitRevision = \"${_revision}\";\n}  // namespace armctl\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} _old)
else()
  set(_old "")
endif()
if(NOT _old STREQUAL _text)
  file(WRITE ${OUTPUT} "${_text}")
endif()
