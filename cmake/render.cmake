# carom_render: the headless OpenGL 3.3 renderer (OSMesa, stb, zlib, DejaVu fonts).
#
# Included from the top CMakeLists.txt when CAROM_WITH_RENDER is on. When run as a script
# (cmake -P render.cmake -DOUT=... -DSHADERS=...), it embeds the GLSL files in shaders/ into one
# C++ source, so the binary runs from any directory.

if(CMAKE_SCRIPT_MODE_FILE)
  # script mode: write OUT with one `{name, source}` entry per shader file
  set(body "// generated from shaders/ by cmake/render.cmake: do not edit\n")
  string(APPEND body "#include \"render/shader_sources.h\"\n\nnamespace carom::render {\n")
  string(APPEND body "const ShaderSource kShaderSources[] = {\n")
  set(count 0)
  string(REPLACE "|" ";" shader_list "${SHADERS}")
  foreach(f ${shader_list})
    get_filename_component(name ${f} NAME)
    file(READ ${f} text)
    string(APPEND body "    {\"${name}\", R\"carom_glsl(${text})carom_glsl\"},\n")
    math(EXPR count "${count} + 1")
  endforeach()
  string(APPEND body "};\nconst int kShaderSourceCount = ${count};\n}  // namespace carom::render\n")
  file(WRITE ${OUT}.tmp "${body}")
  file(RENAME ${OUT}.tmp ${OUT})
  return()
endif()

find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)
find_package(ZLIB)
find_package(Threads REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb)
find_path(GLM_INCLUDE_DIR glm/glm.hpp)

if(NOT OSMESA_FOUND OR NOT ZLIB_FOUND OR NOT STB_INCLUDE_DIR)
  message(WARNING "carom_render: OSMesa, zlib or stb not found (scripts/setup.sh installs them); "
                  "building without the renderer")
  return()
endif()

# shaders embedded at build time; edits to a shader rebuild the library
file(GLOB CAROM_SHADER_FILES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/*.vert
  ${CMAKE_SOURCE_DIR}/shaders/*.frag)
list(SORT CAROM_SHADER_FILES)
string(REPLACE ";" "|" CAROM_SHADER_ARG "${CAROM_SHADER_FILES}")  # a list would split the command
set(CAROM_SHADER_CPP ${CMAKE_BINARY_DIR}/generated/shader_sources.cpp)
add_custom_command(OUTPUT ${CAROM_SHADER_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${CAROM_SHADER_CPP} "-DSHADERS=${CAROM_SHADER_ARG}"
          -P ${CMAKE_SOURCE_DIR}/cmake/render.cmake
  DEPENDS ${CAROM_SHADER_FILES} ${CMAKE_SOURCE_DIR}/cmake/render.cmake
  COMMENT "embedding shaders" VERBATIM)

# the library: every .cpp under src/render/ plus the embedded shaders (carom_module, top level)
carom_module(render MODULES core table physics measure plot EXTRA_SOURCES ${CAROM_SHADER_CPP}
  PRIVATE_LIBS PkgConfig::OSMESA ZLIB::ZLIB Threads::Threads nlohmann_json::nlohmann_json)
target_include_directories(carom_render SYSTEM PRIVATE ${STB_INCLUDE_DIR})
if(GLM_INCLUDE_DIR)
  target_include_directories(carom_render PRIVATE ${GLM_INCLUDE_DIR})
endif()
target_compile_definitions(carom_render PRIVATE
  CAROM_FONT_DIR="/usr/share/fonts/truetype/dejavu")
