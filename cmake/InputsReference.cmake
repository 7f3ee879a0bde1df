# SPDX-License-Identifier: BSD-3-Clause
# docs/inputs.md is the key table as `shearjam --help` prints it (src/config/KeyTable.cpp), so the
# reference cannot drift from the code. ctest `inputs_reference` checks it; after a key changes:
#   cmake -DSHEARJAM=build/shearjam -DDOC=docs/inputs.md -DWRITE=ON -P cmake/InputsReference.cmake
execute_process(COMMAND ${SHEARJAM} --help OUTPUT_VARIABLE help RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${SHEARJAM} --help failed (${rc})")
endif()
string(FIND "${help}" "Input keys" start)
if(start LESS 0)
  message(FATAL_ERROR "${SHEARJAM} --help prints no \"Input keys\" table")
endif()
string(SUBSTRING "${help}" ${start} -1 keys)
set(doc "# Input keys\n\nEvery key of an input file (`[section]` then `key = value`, or `--set section.key=value`),\n")
string(APPEND doc "with its default, meaning and allowed values, as `shearjam --help` prints them: generated\n")
string(APPEND doc "from the key table (src/config/KeyTable.cpp) by cmake/InputsReference.cmake, and checked by\n")
string(APPEND doc "ctest `inputs_reference`. How inputs, `base` files and sweeps work: [usage.md](usage.md).\n\n")
string(APPEND doc "```text\n${keys}```\n")
if(WRITE)
  file(WRITE ${DOC} "${doc}")
  message(STATUS "wrote ${DOC}")
else()
  file(READ ${DOC} have)
  if(NOT have STREQUAL doc)
    message(FATAL_ERROR "${DOC} is not the key table of this build; regenerate it:\n"
                        "  cmake -DSHEARJAM=build/shearjam -DDOC=docs/inputs.md -DWRITE=ON "
                        "-P cmake/InputsReference.cmake")
  endif()
endif()
