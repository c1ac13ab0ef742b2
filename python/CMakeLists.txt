# The `carom` Python package: the compiled part carom._carom (src/python/*.cpp, pybind11) and
# the pure-Python part (python/carom/*.py, *.pyi), laid out in the build tree as
# build/python/carom/ so that PYTHONPATH=build/python imports it, and installed into the
# site-packages folder Debian's python3 reads for the install prefix.
file(GLOB CAROM_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/python/*.cpp)
# NO_EXTRAS: no link-time optimisation (the physics is in the static libraries, not LTO-built)
pybind11_add_module(_carom NO_EXTRAS ${CAROM_PYTHON_SOURCES})
target_include_directories(_carom PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(_carom PRIVATE carom_io carom_measure carom_diagnose carom_report carom_plot carom_warnings
  Python3::NumPy)
if(TARGET carom_render)
  target_link_libraries(_carom PRIVATE carom_render)
  target_compile_definitions(_carom PRIVATE CAROM_HAVE_RENDER=1)
endif()
set(CAROM_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/carom)
set_target_properties(_carom PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CAROM_PYTHON_DIR})
# the pure-Python files, copied when they change (configure_file re-runs CMake on an edit)
file(GLOB CAROM_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/carom/*.py
  ${CMAKE_CURRENT_SOURCE_DIR}/carom/*.pyi ${CMAKE_CURRENT_SOURCE_DIR}/carom/py.typed)
foreach(f ${CAROM_PYTHON_FILES})
  get_filename_component(name ${f} NAME)
  configure_file(${f} ${CAROM_PYTHON_DIR}/${name} COPYONLY)
endforeach()
# which interpreter the module is for (scripts/run.sh prints it), and carom/_build.py: the
# Python version and the folder of the numpy it was built against, which the package adds to
# the path of an interpreter of that version that lacks numpy (a pyenv or venv python3 first on
# PATH, beside Debian's python3-numpy)
file(WRITE ${CMAKE_BINARY_DIR}/python/interpreter "${Python3_EXECUTABLE}\n")
execute_process(COMMAND ${Python3_EXECUTABLE} -c
  "import numpy, os; print(os.path.dirname(os.path.dirname(numpy.__file__)))"
  OUTPUT_VARIABLE CAROM_NUMPY_SITE OUTPUT_STRIP_TRAILING_WHITESPACE)
file(WRITE ${CAROM_PYTHON_DIR}/_build.py
  "# written by python/CMakeLists.txt: the Python and numpy the compiled module was built for\n"
  "PYTHON_VERSION = (${Python3_VERSION_MAJOR}, ${Python3_VERSION_MINOR})\n"
  "NUMPY_SITE = \"${CAROM_NUMPY_SITE}\"\n")
list(APPEND CAROM_PYTHON_FILES ${CAROM_PYTHON_DIR}/_build.py)

# tests: the pytest suite and the notebook, with the build tree's package first on the path
add_test(NAME python_api COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
  ${CMAKE_SOURCE_DIR}/tests/python)
add_test(NAME python_notebook COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/python/run_notebooks.py
  ${CMAKE_SOURCE_DIR}/examples)
add_test(NAME python_example COMMAND ${Python3_EXECUTABLE} ${CMAKE_SOURCE_DIR}/examples/python_quickstart.py
  ${CMAKE_BINARY_DIR}/python_example)
set_tests_properties(python_api python_notebook python_example PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CAROM_BINARY=$<TARGET_FILE:carom>;PYTHONDONTWRITEBYTECODE=1"
  TIMEOUT 300)

# install: into the platform site-packages of the install prefix, as Debian's python3 names it
# (/usr/local -> /usr/local/lib/python3.X/dist-packages, /usr -> /usr/lib/python3/dist-packages,
# any other prefix -> PREFIX/lib/python3.X/site-packages), decided when `cmake --install` runs
install(CODE "
  execute_process(COMMAND \"${Python3_EXECUTABLE}\" \"${CMAKE_SOURCE_DIR}/python/site_dir.py\"
    \"\${CMAKE_INSTALL_PREFIX}\" OUTPUT_VARIABLE carom_site OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR \"carom: cannot find the site-packages folder of \${CMAKE_INSTALL_PREFIX}\")
  endif()
  file(INSTALL DESTINATION \"\${carom_site}/carom\" TYPE FILE FILES ${CAROM_PYTHON_FILES}
    \"$<TARGET_FILE:_carom>\")
")
