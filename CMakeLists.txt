cmake_minimum_required(VERSION 3.20)
project(adaptrace VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(ADAPTRACE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# ThreadSanitizer for the threaded tests (tools/test.sh --tsan); cannot be combined with ASan.
option(ADAPTRACE_TSAN "Build with ThreadSanitizer" OFF)
option(ADAPTRACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADAPTRACE_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets (fuzz/, clang only): just the library and the fuzzers, under ASan + UBSan.
option(ADAPTRACE_FUZZ "Build only the library and the libFuzzer targets (clang)" OFF)

add_compile_options(-Wall -Wextra)
# sqrt and friends need not set errno: lets them compile to single instructions.
add_compile_options(-fno-math-errno)
if(ADAPTRACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ADAPTRACE_TSAN)
  if(ADAPTRACE_SANITIZE)
    message(FATAL_ERROR "ADAPTRACE_TSAN and ADAPTRACE_SANITIZE cannot be used together")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(ADAPTRACE_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(assimp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# The renderer library: everything the CLI, the tests and the benchmarks share.
file(GLOB ADAPTRACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/adaptrace/*.cpp)
add_library(adaptrace_core STATIC ${ADAPTRACE_SOURCES})
target_include_directories(adaptrace_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(adaptrace_core
  PUBLIC TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE embree OpenEXR::OpenEXR assimp::assimp PkgConfig::STB)

if(ADAPTRACE_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

# The CLI lands at build/adaptrace.
file(GLOB ADAPTRACE_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/app/*.cpp)
add_executable(adaptrace ${ADAPTRACE_APP_SOURCES})
target_link_libraries(adaptrace PRIVATE adaptrace_core CLI11::CLI11)
set_target_properties(adaptrace PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(ADAPTRACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ADAPTRACE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
