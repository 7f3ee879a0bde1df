# SPDX-License-Identifier: BSD-3-Clause
# ctest install.consumer: installs this build into a fresh prefix, configures and builds
# tests/consumer against it (nothing but the prefix on CMAKE_PREFIX_PATH) and runs the result.
# cmake -DBUILD_DIR=... -DWORK_DIR=... -DCONSUMER_DIR=... -DGENERATOR=... -DCXX=... -DCC=... -P
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}")
  endif()
  message(STATUS "${what}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f bin/shearjam share/shearjam/analysis/plot_flowcurve.py
    share/shearjam/analysis/shearjam_analysis/tables.py include/shearjam/kernels/core/Box.hpp
    include/shearjam/sim/Configuration.hpp lib/cmake/shearjam/shearjamConfig.cmake)
  if(NOT EXISTS ${prefix}/${f})
    file(GLOB_RECURSE found RELATIVE ${prefix} ${prefix}/*)
    message(FATAL_ERROR "not installed: ${f}\ninstalled: ${found}")
  endif()
endforeach()
step("configure the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build
  -G ${GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${CC}
  -DCMAKE_PREFIX_PATH=${prefix})
step("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
step("run the consumer" ${CMAKE_COMMAND} -E env OMP_PROC_BIND=false ${WORK_DIR}/build/consumer)
message(STATUS "${step_output}")
step("run the installed binary" ${prefix}/bin/shearjam --version)
message(STATUS "${step_output}")
