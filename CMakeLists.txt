cmake_minimum_required(VERSION 3.20)
project(carom VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(CAROM_WERROR "treat warnings as errors" OFF)
option(CAROM_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CAROM_WITH_RENDER "build the OSMesa renderer" ON)
option(CAROM_WITH_BENCH "build the Google Benchmark programs" ON)
option(CAROM_WITH_FUZZ "build the libFuzzer targets of tests/fuzz (clang only)" OFF)
# CAROM_WITH_PYTHON: the `carom` Python module (pybind11, numpy). Unset: on when pybind11, the
# Python headers and numpy are found, quietly off otherwise; ON: their absence is an error.
include(cmake/python.cmake)

include(GNUInstallDirs)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MUPARSER REQUIRED IMPORTED_TARGET muparser)

# warnings and reproducible floating point for every target
add_library(carom_warnings INTERFACE)
target_compile_options(carom_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  -Wimplicit-fallthrough -ffp-contract=off)
if(CAROM_WERROR)
  # GCC 12 reports false -Wrestrict positives inside libstdc++'s std::string
  target_compile_options(carom_warnings INTERFACE -Werror
    $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
endif()
if(CAROM_SANITIZE)
  target_compile_options(carom_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  target_link_options(carom_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(CAROM_WITH_FUZZ)
  # coverage instrumentation everywhere; only the fuzz targets link libFuzzer's main
  target_compile_options(carom_warnings INTERFACE -fsanitize=fuzzer-no-link)
  target_link_options(carom_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()

# One static library per module (STYLE §8): carom_<name> holds every .cpp under src/<name>/
# (a glob, so new files land in their module) and links the modules named after MODULES, and
# nothing else of carom. The link graph is the architecture: the `module_includes` test
# (cmake/check_includes.cmake) fails when a file of a module includes a header of a module it
# does not link. A module without sources yet is an INTERFACE library. Each is also
# carom::<name>, the name find_package(carom) gives it.
set_property(GLOBAL PROPERTY CAROM_MODULE_NAMES "")
function(carom_module name)
  cmake_parse_arguments(PARSE_ARGV 1 M "" "" "MODULES;PUBLIC_LIBS;PRIVATE_LIBS;EXTRA_SOURCES")
  set(target carom_${name})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${name}/*.cpp)
  if(sources OR M_EXTRA_SOURCES)
    add_library(${target} STATIC ${sources} ${M_EXTRA_SOURCES})
    set(scope PUBLIC)
  else()
    add_library(${target} INTERFACE)
    set(scope INTERFACE)
  endif()
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  if(scope STREQUAL "PUBLIC")
    target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/src)
    target_link_libraries(${target} PRIVATE carom_warnings ${M_PRIVATE_LIBS})
  endif()
  foreach(m ${M_MODULES})
    target_link_libraries(${target} ${scope} carom_${m})
  endforeach()
  target_link_libraries(${target} ${scope} ${M_PUBLIC_LIBS})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  add_library(carom::${name} ALIAS ${target})
  set_property(GLOBAL APPEND PROPERTY CAROM_MODULE_NAMES ${name})
  set_property(GLOBAL PROPERTY CAROM_MODULE_DEPS_${name} ${M_MODULES})
endfunction()

carom_module(core PUBLIC_LIBS Eigen3::Eigen)
carom_module(table MODULES core)
# the cue strike is part of physics (physics/strike.h): shot laws need it, scenes apply it
carom_module(physics MODULES core table PRIVATE_LIBS PkgConfig::MUPARSER)
carom_module(io MODULES core table physics PRIVATE_LIBS nlohmann_json::nlohmann_json)
carom_module(measure MODULES core table physics PRIVATE_LIBS nlohmann_json::nlohmann_json)
# figures as SVG or PNG, no GL
carom_module(plot MODULES core)
carom_module(diagnose MODULES core table physics io measure
  PUBLIC_LIBS nlohmann_json::nlohmann_json)
# the robustness harness: random and adversarial shots, the exact invariant checker
carom_module(stress MODULES core table physics)
if(CAROM_WITH_RENDER)
  include(cmake/render.cmake OPTIONAL RESULT_VARIABLE CAROM_RENDER_CMAKE)
endif()
# every report and every figure of one (what compare, fit, diagnose, empirical and law --plot
# write), handed to one figure sink (report/figure_sink.h): SVG always, PNG through the renderer
# when the build has it (CAROM_HAVE_RENDER; render counts as linked either way, as for the CLI)
carom_module(report MODULES core table physics io measure plot diagnose
  PUBLIC_LIBS nlohmann_json::nlohmann_json)
if(TARGET carom_render)
  target_link_libraries(carom_report PUBLIC carom_render)
  target_compile_definitions(carom_report PRIVATE CAROM_HAVE_RENDER=1)
endif()
set_property(GLOBAL PROPERTY CAROM_MODULE_DEPS_report core table physics io measure plot diagnose render)

# the command line: a table of subcommands on top of the libraries, no physics of its own
file(GLOB CAROM_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(carom ${CAROM_CLI_SOURCES})
target_include_directories(carom PRIVATE src)
target_link_libraries(carom PRIVATE carom_io carom_measure carom_diagnose carom_report carom_stress carom_plot
  CLI11::CLI11 carom_warnings)
# render counts as linked even when the build leaves it out: the CLI's render commands are then
# compiled out (CAROM_HAVE_RENDER)
set(CAROM_CLI_MODULES core table physics io measure plot diagnose report stress render)
if(TARGET carom_render)
  target_link_libraries(carom PRIVATE carom_render)
  target_compile_definitions(carom PRIVATE CAROM_HAVE_RENDER=1)
endif()
set_property(GLOBAL APPEND PROPERTY CAROM_MODULE_NAMES cli)
set_property(GLOBAL PROPERTY CAROM_MODULE_DEPS_cli ${CAROM_CLI_MODULES})

# the Python module (src/python/, python/carom/, added below with the tests): linked like the
# CLI, on top of the libraries; checked against this link graph even when the build leaves it out
set_property(GLOBAL APPEND PROPERTY CAROM_MODULE_NAMES python)
set_property(GLOBAL PROPERTY CAROM_MODULE_DEPS_python core table physics io measure plot diagnose report render)

# the link graph as the include check reads it (a module the build leaves out, such as render
# without OSMesa, is still checked against what it would link)
get_property(CAROM_MODULE_NAMES GLOBAL PROPERTY CAROM_MODULE_NAMES)
if(NOT render IN_LIST CAROM_MODULE_NAMES)
  list(APPEND CAROM_MODULE_NAMES render)
  set_property(GLOBAL PROPERTY CAROM_MODULE_DEPS_render core table physics measure plot)
endif()
set(CAROM_MODULES_FILE ${CMAKE_BINARY_DIR}/carom_modules.cmake)
set(modules_text "# written by CMakeLists.txt: each module and the modules it links\n")
string(APPEND modules_text "set(CAROM_MODULE_NAMES ${CAROM_MODULE_NAMES})\n")
foreach(m ${CAROM_MODULE_NAMES})
  get_property(deps GLOBAL PROPERTY CAROM_MODULE_DEPS_${m})
  string(APPEND modules_text "set(CAROM_DEPS_${m} ${deps})\n")
endforeach()
file(WRITE ${CAROM_MODULES_FILE} "${modules_text}")

# examples: carom used as a library, built with everything else and run by the tests
add_executable(simulate_and_render examples/simulate_and_render.cpp)
target_link_libraries(simulate_and_render PRIVATE carom_io carom_diagnose carom_warnings)
if(TARGET carom_render)
  target_link_libraries(simulate_and_render PRIVATE carom_render)
else()
  set_target_properties(simulate_and_render PROPERTIES EXCLUDE_FROM_ALL ON)
endif()

# tests: one Catch2 binary, registered test case by test case
enable_testing()
find_package(Catch2 REQUIRED)
file(GLOB_RECURSE CAROM_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
list(FILTER CAROM_TEST_SOURCES EXCLUDE REGEX "tests/fuzz/")
if(NOT TARGET carom_render)
  list(FILTER CAROM_TEST_SOURCES EXCLUDE REGEX "tests/render/")
  list(FILTER CAROM_TEST_SOURCES EXCLUDE REGEX "tests/examples/")
  # the report pictures drawn with the renderer's font
  list(FILTER CAROM_TEST_SOURCES EXCLUDE REGEX "tests/report/(compare_figures|empirical_field_map)_test")
endif()
add_executable(carom_tests ${CAROM_TEST_SOURCES})
target_include_directories(carom_tests PRIVATE tests src)
target_link_libraries(carom_tests PRIVATE carom_io carom_measure carom_diagnose carom_report carom_stress
  carom_plot nlohmann_json::nlohmann_json Catch2::Catch2 carom_warnings)
target_compile_definitions(carom_tests PRIVATE
  CAROM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CAROM_BINARY="$<TARGET_FILE:carom>")
add_dependencies(carom_tests carom)
if(TARGET carom_render)
  target_link_libraries(carom_tests PRIVATE carom_render)
  add_dependencies(carom_tests simulate_and_render)  # run by tests/examples, beside CAROM_BINARY
endif()
include(Catch)
catch_discover_tests(carom_tests)

# the Python module, its pytest suite, notebook and example (python/CMakeLists.txt)
if(CAROM_WITH_PYTHON)
  add_subdirectory(python)
endif()

# the include check of the link graph, and the installed package used by a consumer
add_test(NAME module_includes COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
  -DMODULES=${CAROM_MODULES_FILE} -P ${CMAKE_SOURCE_DIR}/cmake/check_includes.cmake)
add_test(NAME install_and_find_package COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
  -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}/install_test
  -DCXX=${CMAKE_CXX_COMPILER} -DCONFIG=$<CONFIG> -P ${CMAKE_SOURCE_DIR}/cmake/install_test.cmake)
set_tests_properties(install_and_find_package PROPERTIES TIMEOUT 600)

if(CAROM_WITH_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB CAROM_BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
    foreach(src ${CAROM_BENCH_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE carom_io carom_diagnose benchmark::benchmark carom_warnings)
      target_compile_definitions(${name} PRIVATE CAROM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
      if(TARGET carom_render AND name MATCHES "render")
        target_link_libraries(${name} PRIVATE carom_render)
      elseif(name MATCHES "render")
        set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL ON)
      endif()
    endforeach()
  endif()
  # validation programs with their own main
  add_executable(diagnose_battery bench/diagnose_battery.cpp)
  target_link_libraries(diagnose_battery PRIVATE carom_io carom_diagnose CLI11::CLI11 carom_warnings)
  add_executable(empirical_contacts bench/empirical_contacts.cpp)
  target_link_libraries(empirical_contacts PRIVATE carom_io carom_diagnose carom_warnings)
endif()

# libFuzzer targets: one per reader (scripts/fuzz.sh runs them, with CAROM_SANITIZE=ON)
if(CAROM_WITH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CAROM_WITH_FUZZ needs clang (CXX=clang++)")
  endif()
  file(GLOB CAROM_FUZZ_SOURCES CONFIGURE_DEPENDS tests/fuzz/fuzz_*.cpp)
  foreach(src ${CAROM_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_include_directories(${name} PRIVATE tests/fuzz)
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE carom_io carom_measure carom_warnings)
  endforeach()
endif()

# install: headers, libraries and the CLI, with carom::<module> targets for find_package(carom)
set(CAROM_INSTALL_TARGETS carom_warnings carom_core carom_table carom_physics carom_io carom_measure
  carom_plot carom_diagnose carom_report carom_stress)
if(TARGET carom_render)
  list(APPEND CAROM_INSTALL_TARGETS carom_render)
  set(CAROM_HAVE_RENDER ON)
else()
  set(CAROM_HAVE_RENDER OFF)
endif()
set_target_properties(carom_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS ${CAROM_INSTALL_TARGETS} EXPORT caromTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS carom RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/carom DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(CAROM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/carom)
install(EXPORT caromTargets NAMESPACE carom:: DESTINATION ${CAROM_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/caromConfig.cmake.in ${CMAKE_BINARY_DIR}/caromConfig.cmake
  INSTALL_DESTINATION ${CAROM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/caromConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/caromConfig.cmake ${CMAKE_BINARY_DIR}/caromConfigVersion.cmake
  DESTINATION ${CAROM_CMAKE_DIR})
