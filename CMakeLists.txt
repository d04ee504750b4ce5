cmake_minimum_required(VERSION 3.22)
project(artisan VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ARTISAN_WERROR "Treat warnings as errors" OFF)
option(ARTISAN_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(ARTISAN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ARTISAN_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
set(ARTISAN_SANITIZE "" CACHE STRING
  "Sanitizers for every target: empty, 'address' (ASan + UBSan) or 'thread' (TSan)")
set_property(CACHE ARTISAN_SANITIZE PROPERTY STRINGS "" address thread)

# Sanitizers apply to every target (a sanitized library linked into an unsanitized test would
# miss most reports), so they are the one thing set globally. scripts/ci-sanitizers uses them.
if(ARTISAN_SANITIZE STREQUAL "address")
  # float-cast-overflow (e.g. a huge double from the command line cast to int) is part of
  # clang's "undefined" group but not GCC's: named explicitly.
  # Minus three UBSan checks: null and object-size, whose faults ASan reports itself (a null
  # access is its SEGV, an object-size overrun its buffer overflow), and pointer-overflow
  # (address arithmetic that wraps). Together they doubled the instrumented compile time of the
  # Eigen-heavy sources (extraction.cpp: 49 s with them, 30 s without, clang 14 -O1), which
  # kept CI over its 30 minutes.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow
    -fno-sanitize=null,object-size,pointer-overflow
    -fno-sanitize-recover=undefined,float-cast-overflow -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
elseif(ARTISAN_SANITIZE STREQUAL "thread")
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # GCC has no ignore list: oneTBB's inlined header code would be instrumented and reported.
    message(FATAL_ERROR "ARTISAN_SANITIZE=thread needs clang (its -fsanitize-ignorelist keeps "
      "oneTBB's header code uninstrumented); configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer
    -fsanitize-ignorelist=${CMAKE_SOURCE_DIR}/scripts/sanitizer-suppressions/tsan-ignorelist.txt)
  add_link_options(-fsanitize=thread)
elseif(NOT ARTISAN_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ARTISAN_SANITIZE must be empty, 'address' or 'thread', got "
    "'${ARTISAN_SANITIZE}'")
endif()
if(ARTISAN_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ARTISAN_BUILD_FUZZERS needs clang (libFuzzer); configure with "
      "-DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage instrumentation for the libraries the fuzzers link; fuzz/ adds the libFuzzer main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings are set per target through this interface library, never globally.
add_library(artisan_warnings INTERFACE)
# -Wno-restrict on GCC: GCC 12 reports a false -Wrestrict inside std::string's operator+ at -O3
# (GCC bug 105329), which -Werror turns into a build failure in code that is correct.
target_compile_options(artisan_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${ARTISAN_WERROR}>:-Werror>)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(TBB REQUIRED)
find_package(PNG REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(fcl REQUIRED)
find_package(ompl REQUIRED)
find_package(Bullet REQUIRED)
find_package(assimp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(orocos_kdl REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(embree 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

# Some Debian packages export variables rather than targets: wrap them once here so modules
# link to targets only.
add_library(artisan_ompl INTERFACE)
target_include_directories(artisan_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(artisan_ompl INTERFACE ${OMPL_LIBRARIES})
add_library(artisan_bullet INTERFACE)
target_include_directories(artisan_bullet SYSTEM INTERFACE ${BULLET_INCLUDE_DIRS})
target_link_libraries(artisan_bullet INTERFACE ${BULLET_LIBRARIES})
add_library(artisan_urdfdom INTERFACE)
target_include_directories(artisan_urdfdom SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})
target_link_libraries(artisan_urdfdom INTERFACE ${urdfdom_LIBRARIES})
add_library(artisan_kdl INTERFACE)
target_include_directories(artisan_kdl SYSTEM INTERFACE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(artisan_kdl INTERFACE ${orocos_kdl_LIBRARIES})

add_subdirectory(common)
add_subdirectory(scenes)
add_subdirectory(sensorsim)
add_subdirectory(modeling)
add_subdirectory(twin)
add_subdirectory(store)
add_subdirectory(planning)
add_subdirectory(cli)

if(ARTISAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARTISAN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
if(ARTISAN_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
