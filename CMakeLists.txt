cmake_minimum_required(VERSION 3.24)
# C is required: VTK's CMake config looks for MPI's C compiler wrapper.
project(Rotafold VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Folding motion of rotationally symmetric curved-crease origami")

# The date of this version's entry in packaging/debian/changelog (the manual pages carry it).
set(ROTAFOLD_RELEASE_DATE 2026-12-18)
include(GNUInstallDirs)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(ROTAFOLD_STRICT_BUILD "Treat warnings as errors (-Wall -Wextra -Wshadow -Werror)" OFF)
set(ROTAFOLD_SANITIZER "none" CACHE STRING "Sanitizer: none, address, undefined, address,undefined")
# The core alone (geometry, motion, file formats): no Qt, no VTK; its tests and benchmarks only.
option(ROTAFOLD_CORE_ONLY "Build and test only the Qt-free core (rotafold::core)" OFF)
option(ROTAFOLD_BUILD_GUI "Build the Qt/VTK desktop application" ON)
if(ROTAFOLD_CORE_ONLY)
  set(ROTAFOLD_BUILD_GUI OFF)
endif()
option(ROTAFOLD_BUILD_BENCHMARKS "Build the Google Benchmark suite" ON)
option(BUILD_TESTING "Build the test suite" ON)
option(ROTAFOLD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)
# Each large target parses the standard library, Eigen and GoogleTest headers once instead of in
# every file (docs/dev/TESTING.md has the build times with and without). The core preset builds
# without them, so that every file there still includes what it uses.
option(ROTAFOLD_PRECOMPILED_HEADERS "Precompile the common headers of the large targets" ON)
function(rotafold_precompile_headers target)
  if(ROTAFOLD_PRECOMPILED_HEADERS)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()

# Warnings for our own targets only (VTK and Qt headers are system includes).
add_library(rotafold_warnings INTERFACE)
target_compile_options(rotafold_warnings INTERFACE -Wall -Wextra -Wshadow -Wpedantic
                       -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
if(ROTAFOLD_STRICT_BUILD)
  target_compile_options(rotafold_warnings INTERFACE -Werror)
endif()
if(NOT ROTAFOLD_SANITIZER STREQUAL "none")
  # Any finding fails the test: UBSan would otherwise only print and carry on.
  add_compile_options(-fsanitize=${ROTAFOLD_SANITIZER} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ROTAFOLD_SANITIZER})
endif()
if(ROTAFOLD_SANITIZER STREQUAL "none" AND NOT ROTAFOLD_FUZZ AND
   NOT CMAKE_BUILD_TYPE STREQUAL "Debug")
  # Debian's hardening (as dpkg-buildflags sets it): checked libc calls, relocations resolved
  # and made read-only at start. No stack protector: it would cost the per-sample loops.
  add_compile_definitions(_FORTIFY_SOURCE=2)
  add_link_options(-Wl,-z,relro -Wl,-z,now)
endif()
if(ROTAFOLD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ROTAFOLD_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Coverage feedback from all of our code; the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED CONFIG
             HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/nlopt_cxx)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
if(NOT ROTAFOLD_CORE_ONLY)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui)
endif()
if(ROTAFOLD_BUILD_GUI)
  find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets OpenGL OpenGLWidgets)
  # Always name the components: a bare find_package(VTK) looks for Qt5 and fails.
  find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel CommonExecutionModel
               FiltersSources FiltersGeneral RenderingCore RenderingOpenGL2 RenderingUI
               RenderingAnnotation InteractionStyle IOImage IOGeometry IOPLY)
endif()

# The layers, each in its own top-level folder (docs/dev/ARCHITECTURE.md):
#   core    geometry, motion, file formats — C++20, Eigen, nlopt, nlohmann-json; no Qt
#   model   the document: undo, files, autosave, background evaluation — QtCore/QtGui
#   render  offscreen VTK rendering of frames (animations) — no Qt
#   ui      widgets and the VTK viewport — Qt Widgets
#   app     the two executables, rotafold and rotafold-cli
add_subdirectory(core)
if(NOT ROTAFOLD_CORE_ONLY)
  set(CMAKE_AUTOMOC ON)
  set(CMAKE_AUTORCC ON)
  add_subdirectory(model)
  if(ROTAFOLD_BUILD_GUI)
    add_subdirectory(render)
    add_subdirectory(ui)
  endif()
  add_subdirectory(app)
  add_subdirectory(packaging/linux)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ROTAFOLD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

message(STATUS "Rotafold ${PROJECT_VERSION} configuration:")
message(STATUS "  build type     ${CMAKE_BUILD_TYPE}")
message(STATUS "  strict build   ${ROTAFOLD_STRICT_BUILD}")
message(STATUS "  sanitizer      ${ROTAFOLD_SANITIZER}")
message(STATUS "  Eigen          ${Eigen3_VERSION}")
message(STATUS "  nlopt          ${NLopt_VERSION}")
message(STATUS "  nlohmann_json  ${nlohmann_json_VERSION}")
message(STATUS "  core only      ${ROTAFOLD_CORE_ONLY}")
message(STATUS "  Qt             ${Qt6_VERSION}")
message(STATUS "  GUI (VTK)      ${ROTAFOLD_BUILD_GUI} ${VTK_VERSION}")
message(STATUS "  tests          ${BUILD_TESTING}")
message(STATUS "  benchmarks     ${ROTAFOLD_BUILD_BENCHMARKS}")
