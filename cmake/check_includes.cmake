# The link graph is the architecture (STYLE §8): fails when a file of a module includes a header
# of a module its library does not link.
#
# Run as a script: cmake -DSOURCE_DIR=<tree> -DMODULES=<file> -P check_includes.cmake
# MODULES is written by the top CMakeLists.txt: one `set(CAROM_DEPS_<module> <modules>)` per
# module plus `set(CAROM_MODULE_NAMES <modules>)`. For every file under src/<module>/ and
# include/carom/<module>/, each `#include "carom/<m>/..."` (a public header) or
# `#include "<m>/..."` (a private header under src/<m>/) must name the module itself or one it
# links directly; a private header of another module is never allowed, nor a private header in a
# public one (private headers are not installed).
# A folder under src/ or include/carom/ that belongs to no module fails too: its files would be
# in no library.

cmake_policy(VERSION 3.20)
if(NOT SOURCE_DIR OR NOT MODULES)
  message(FATAL_ERROR "usage: cmake -DSOURCE_DIR=... -DMODULES=... -P check_includes.cmake")
endif()
include(${MODULES})

set(problems "")
set(checked 0)
string(REPLACE ";" ", " all_modules "${CAROM_MODULE_NAMES}")

# folders that belong to no module
foreach(root src include/carom)
  file(GLOB entries LIST_DIRECTORIES true RELATIVE ${SOURCE_DIR}/${root} ${SOURCE_DIR}/${root}/*)
  foreach(e ${entries})
    if(IS_DIRECTORY ${SOURCE_DIR}/${root}/${e} AND NOT e IN_LIST CAROM_MODULE_NAMES)
      list(APPEND problems "${root}/${e}/: belongs to no module (modules: ${all_modules})")
    endif()
  endforeach()
endforeach()

foreach(module ${CAROM_MODULE_NAMES})
  set(allowed ${module} ${CAROM_DEPS_${module}})
  string(REPLACE ";" ", " links "${CAROM_DEPS_${module}}")
  file(GLOB_RECURSE files RELATIVE ${SOURCE_DIR}
    ${SOURCE_DIR}/src/${module}/*.cpp ${SOURCE_DIR}/src/${module}/*.h ${SOURCE_DIR}/src/${module}/*.inc
    ${SOURCE_DIR}/include/carom/${module}/*.h)
  foreach(f ${files})
    math(EXPR checked "${checked} + 1")
    file(STRINGS ${SOURCE_DIR}/${f} lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" header "${line}")
      set(target "")
      set(private FALSE)
      if(header MATCHES "^carom/([^/]+)/")
        set(target ${CMAKE_MATCH_1})
      elseif(header MATCHES "^([^/]+)/" AND CMAKE_MATCH_1 IN_LIST CAROM_MODULE_NAMES)
        set(target ${CMAKE_MATCH_1})
        set(private TRUE)
      endif()
      if(target STREQUAL "")
        continue()
      endif()
      if(private AND f MATCHES "^include/")
        list(APPEND problems "${f}: a public header includes \"${header}\", a private header (not installed)")
      elseif(private AND NOT target STREQUAL module)
        list(APPEND problems "${f}: includes \"${header}\", a private header of carom_${target}")
      elseif(NOT target IN_LIST allowed)
        list(APPEND problems
          "${f}: includes \"${header}\" but carom_${module} does not link carom_${target} (it links: ${links})")
      endif()
    endforeach()
  endforeach()
endforeach()

if(problems)
  list(LENGTH problems n)
  string(REPLACE ";" "\n  " text "${problems}")
  message(FATAL_ERROR "module includes: ${n} problem(s) in ${checked} files:\n  ${text}")
endif()
message(STATUS "module includes: ${checked} files, every include within the link graph")
