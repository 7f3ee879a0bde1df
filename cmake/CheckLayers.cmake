# SPDX-License-Identifier: BSD-3-Clause
# The layering check (ctest `layering`): includes point down the plan only,
#   app -> run -> io -> sim -> config,   kernels/ below (header-only device code, in folders
#   that are layers of their own: see below),
# so the engine never reaches its storage or its workflows, nor storage the command line.
# Usage: cmake -DROOT=<tree holding src/ and kernels/> -P CheckLayers.cmake
# Prints every offending include as "file:line: ..." and fails when there is one.
cmake_minimum_required(VERSION 3.16)
if(NOT ROOT)
  message(FATAL_ERROR "CheckLayers.cmake: pass -DROOT=<source tree>")
endif()

# What each folder may include besides itself. "kernels" stands for kernels/ headers, which are
# included by their kernels/ folder ("core/Box.hpp"), or bare for the few at its top
# ("KokkosCompat.hpp"). config/ stays free of Kokkos (it is built without it:
# src/CMakeLists.txt), so a kernel header there is an upward arrow too.
set(layers app run io sim config)
set(below_app run io sim config kernels)
set(below_run io sim config kernels)
set(below_io sim config kernels)
set(below_sim config kernels)
set(below_config "")
# Inside kernels/, the folders are layers too (any may include the top's headers):
#   solver -> physics, host -> neighbors -> core;   observables -> physics.
set(kernel_layers core neighbors host physics solver observables)
set(below_core "")
set(below_neighbors core)
set(below_host neighbors core)
set(below_physics neighbors core)
set(below_solver physics host neighbors core)
set(below_observables physics neighbors core)

file(GLOB kernel_headers RELATIVE ${ROOT}/kernels ${ROOT}/kernels/*.hpp ${ROOT}/kernels/*.h)
set(violations 0)

# Checks one file of folder `layer` (app, ..., config, kernels).
function(check_file file layer)
  # One list item per line: brackets and semicolons, which CMake lists treat specially, blanked.
  file(READ ${file} text)
  string(REGEX REPLACE "[][;]" " " text "${text}")
  string(REPLACE "\n" ";" lines "${text}")
  file(RELATIVE_PATH shown ${ROOT} ${file})
  set(allowed ${layer} ${below_${layer}})
  list(JOIN allowed ", " may)
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*[\"<]([^\">]*)[\">]")
      continue()
    endif()
    set(target ${CMAKE_MATCH_1})
    set(to "")
    if(target MATCHES "\\.\\.")
      set(to "a relative path")
    elseif(target MATCHES "^([A-Za-z0-9_]+)/")
      if(CMAKE_MATCH_1 IN_LIST layers)
        set(to ${CMAKE_MATCH_1})
      elseif(CMAKE_MATCH_1 IN_LIST kernel_layers AND EXISTS ${ROOT}/kernels/${target})
        # A kernels/ folder: "kernels" from src/, the folder itself from inside kernels/.
        if(layer IN_LIST kernel_layers)
          set(to ${CMAKE_MATCH_1})
        else()
          set(to kernels)
        endif()
      endif()
    elseif(NOT layer IN_LIST kernel_layers AND target IN_LIST kernel_headers)
      set(to kernels)
    endif()
    if(to STREQUAL "" OR to IN_LIST allowed)
      continue()
    endif()
    message("${shown}:${number}: #include \"${target}\" reaches ${to}; "
            "${layer}/ may include only ${may} (cmake/CheckLayers.cmake)")
    math(EXPR violations "${violations} + 1")
  endforeach()
  set(violations ${violations} PARENT_SCOPE)
endfunction()

# Every folder of src/ and of kernels/ must have its place in the plan, so that a new one is not
# silently skipped.
function(check_folders top plan)
  file(GLOB folders RELATIVE ${ROOT}/${top} ${ROOT}/${top}/*)
  foreach(folder IN LISTS folders)
    if(IS_DIRECTORY ${ROOT}/${top}/${folder} AND NOT folder IN_LIST ${plan})
      message("${top}/${folder}/: a folder outside the layer plan; give it a place in "
              "cmake/CheckLayers.cmake")
      math(EXPR violations "${violations} + 1")
    endif()
  endforeach()
  set(violations ${violations} PARENT_SCOPE)
endfunction()
check_folders(src layers)
check_folders(kernels kernel_layers)

foreach(layer IN LISTS layers)
  file(GLOB_RECURSE files ${ROOT}/src/${layer}/*.hpp ${ROOT}/src/${layer}/*.cpp
       ${ROOT}/src/${layer}/*.h ${ROOT}/src/${layer}/*.cc)
  foreach(file IN LISTS files)
    check_file(${file} ${layer})
  endforeach()
endforeach()
# The headers at the top of kernels/ (KokkosCompat.hpp) sit below every folder: nothing else.
foreach(layer IN LISTS kernel_layers ITEMS "")
  if(layer STREQUAL "")
    file(GLOB files ${ROOT}/kernels/*.hpp ${ROOT}/kernels/*.h)
    set(layer core)  # as low as core: no folder of kernels/
    set(below_core "")
  else()
    file(GLOB_RECURSE files ${ROOT}/kernels/${layer}/*.hpp ${ROOT}/kernels/${layer}/*.h)
  endif()
  foreach(file IN LISTS files)
    check_file(${file} ${layer})
  endforeach()
endforeach()

if(violations GREATER 0)
  message(FATAL_ERROR "layering: ${violations} violation(s) of the layer plan")
endif()
message("layering: every include in ${ROOT}/src and kernels/ points down the plan")
