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

# physics, shots, files, measurement and diagnosis: no GL
file(GLOB_RECURSE CAROM_CORE_SOURCES CONFIGURE_DEPENDS
  src/core/*.cpp src/table/*.cpp src/physics/*.cpp src/shot/*.cpp src/io/*.cpp
  src/measure/*.cpp src/diagnose/*.cpp)
add_library(carom_core STATIC ${CAROM_CORE_SOURCES})
target_include_directories(carom_core PUBLIC include PRIVATE src)
target_link_libraries(carom_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PkgConfig::MUPARSER carom_warnings)

if(CAROM_WITH_RENDER)
  include(cmake/render.cmake OPTIONAL RESULT_VARIABLE CAROM_RENDER_CMAKE)
endif()

file(GLOB CAROM_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
add_executable(carom ${CAROM_CLI_SOURCES})
target_include_directories(carom PRIVATE src)
target_link_libraries(carom PRIVATE carom_core CLI11::CLI11 carom_warnings)
if(TARGET carom_render)
  target_link_libraries(carom PRIVATE carom_render)
  target_compile_definitions(carom PRIVATE CAROM_HAVE_RENDER=1)
endif()

# tests: one Catch2 binary, registered test case by test case
enable_testing()
find_package(Catch2 REQUIRED)
file(GLOB_RECURSE CAROM_TEST_SOURCES CONFIGURE_DEPENDS tests/*.cpp)
list(FILTER CAROM_TEST_SOURCES EXCLUDE REGEX "tests/fuzz/")
if(NOT TARGET carom_render)
  list(FILTER CAROM_TEST_SOURCES EXCLUDE REGEX "tests/render/")
endif()
add_executable(carom_tests ${CAROM_TEST_SOURCES})
target_include_directories(carom_tests PRIVATE tests src)
target_link_libraries(carom_tests PRIVATE carom_core Catch2::Catch2 carom_warnings)
if(TARGET carom_render)
  target_link_libraries(carom_tests PRIVATE carom_render)
endif()
target_compile_definitions(carom_tests PRIVATE
  CAROM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CAROM_BINARY="$<TARGET_FILE:carom>")
add_dependencies(carom_tests carom)
include(Catch)
catch_discover_tests(carom_tests)

if(CAROM_WITH_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB CAROM_BENCH_SOURCES CONFIGURE_DEPENDS bench/*_bench.cpp)
    foreach(src ${CAROM_BENCH_SOURCES})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE carom_core benchmark::benchmark carom_warnings)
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
  target_link_libraries(diagnose_battery PRIVATE carom_core CLI11::CLI11 carom_warnings)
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
    target_link_libraries(${name} PRIVATE carom_core carom_warnings)
  endforeach()
endif()
