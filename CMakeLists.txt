# The NPR wall: an interactive non-photorealistic canvas for tiled projector walls.
cmake_minimum_required(VERSION 3.25)
project(npr_wall VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(NPR_WERROR "Treat warnings as errors" OFF)
option(NPR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NPR_FUZZ "Link fuzz targets against libFuzzer (needs clang)" OFF)
option(NPR_BUILD_TESTS "Build the tests" ON)
option(NPR_BUILD_BENCHMARKS "Build the benchmarks" ON)

# Every dependency is a Debian 12 package; nothing is vendored or fetched.
find_package(glm REQUIRED)
find_package(OpenImageIO REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# Linked by the renderer (GLFW, EGL, OpenGL), the wall (ZeroMQ, cppzmq, zstd), touch input
# (hidapi, liblo) and calibration (libzip, pugixml).
find_package(glfw3 3.3 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(cppzmq REQUIRED)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo) # OSC for TUIO
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy) # OpenGL and EGL entry points
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip) # MPCDI containers (its CMake config needs the zip tools)
find_package(pugixml REQUIRED) # and their mpcdi.xml
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib) # the status page (master/operator)

# No fused multiply-add contraction: vectorised and scalar clones of the step (and any two
# machines) must compute the same bits, so a replayed session reproduces the canvas exactly.
add_compile_options(-ffp-contract=off)

add_library(npr_warnings INTERFACE)
target_compile_options(npr_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${NPR_WERROR}>:-Werror>)

if(NPR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(shared)
add_subdirectory(calibration)
add_subdirectory(master)
add_subdirectory(render_node)

if(NPR_BUILD_TESTS)
  find_package(Imath CONFIG REQUIRED) # the binary16 cells' test reads halves through Imath::half too
  enable_testing()
  add_subdirectory(tests)
endif()

# cmake --install: the five programs, the configs, sessions and pictures (docs/DEPLOY.md).
install(TARGETS npr-master npr-wall npr-render-node npr-calibrate npr-input RUNTIME DESTINATION bin)
install(DIRECTORY configs assets DESTINATION share/npr-wall)
install(DIRECTORY deploy/systemd DESTINATION share/npr-wall)
include(cmake/Packaging.cmake)
