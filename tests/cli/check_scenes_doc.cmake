# Fails when docs/scenes.md differs from `sinter schema` (regenerate with
#   ./build/sinter schema > docs/scenes.md).
execute_process(COMMAND ${SINTER} schema OUTPUT_VARIABLE generated RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "sinter schema failed (${rc})")
endif()
file(READ ${DOC} committed)
if(NOT generated STREQUAL committed)
  message(FATAL_ERROR "docs/scenes.md is out of date: run ./build/sinter schema > docs/scenes.md")
endif()
