# Finds what the Python module needs (included from the top CMakeLists.txt before any target):
# an interpreter that imports numpy, its headers (Development.Module) and pybind11. Sets the
# cache option CAROM_WITH_PYTHON: on when everything is found and the option was not given, an
# error when it was given ON and something is missing; off by default under the sanitizers.
# With the module on, every static library is compiled position-independent (they are linked
# into a shared object).

set(carom_python_wanted "${CAROM_WITH_PYTHON}")
# a sanitized build leaves it out unless asked: an extension module built with ASan loads only
# into a python3 with the sanitizer runtime preloaded
if(NOT DEFINED CAROM_WITH_PYTHON AND (CAROM_SANITIZE OR CAROM_WITH_FUZZ))
  set(CAROM_WITH_PYTHON OFF CACHE BOOL "build the carom Python module (pybind11, numpy)")
endif()
if(NOT DEFINED CAROM_WITH_PYTHON OR CAROM_WITH_PYTHON)
  # the interpreter: the first python3 on PATH that imports numpy, else Debian's /usr/bin/python3
  # (a python3 of pyenv or a venv first on PATH often lacks Debian's numpy)
  if(NOT Python3_EXECUTABLE)
    find_program(carom_path_python3 python3)
    foreach(candidate ${carom_path_python3} /usr/bin/python3)
      if(EXISTS "${candidate}")
        execute_process(COMMAND "${candidate}" -c "import numpy" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
        if(rc EQUAL 0)
          set(Python3_EXECUTABLE "${candidate}" CACHE FILEPATH "the Python the carom module is built for")
          break()
        endif()
      endif()
    endforeach()
  endif()
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module NumPy)
  if(Python3_FOUND AND Python3_NumPy_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    set(carom_python_found ON)
  else()
    set(carom_python_found OFF)
  endif()
  if(carom_python_wanted AND NOT carom_python_found)
    message(FATAL_ERROR "CAROM_WITH_PYTHON=ON but pybind11, the Python headers or numpy were not found "
                        "(scripts/setup.sh installs pybind11-dev, python3-dev and python3-numpy)")
  endif()
  set(CAROM_WITH_PYTHON ${carom_python_found} CACHE BOOL "build the carom Python module (pybind11, numpy)")
endif()
if(CAROM_WITH_PYTHON)
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  message(STATUS "carom Python module: on (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")
else()
  message(STATUS "carom Python module: off")
endif()
