cmake_minimum_required(VERSION 3.20)
project(adaptrace VERSION 0.1 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Rebuilds of unchanged sources (a fresh clone, another build folder) come from ccache's cache.
find_program(ADAPTRACE_CCACHE ccache)
if(ADAPTRACE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${ADAPTRACE_CCACHE})
endif()

option(ADAPTRACE_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
# ThreadSanitizer for the threaded tests (tools/test.sh --tsan); cannot be combined with ASan.
option(ADAPTRACE_TSAN "Build with ThreadSanitizer" OFF)
option(ADAPTRACE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADAPTRACE_BUILD_BENCH "Build the benchmarks" ON)
# Rendering across processes (src/adaptrace/distributed/, docs/distributed.md): built when
# MPI is found; without a launcher (mpirun, srun) the binary runs as one process either way.
option(ADAPTRACE_MPI "Build MPI support (when find_package(MPI) finds it)" ON)
# libFuzzer targets (fuzz/, clang only): just the library and the fuzzers, under ASan + UBSan.
option(ADAPTRACE_FUZZ "Build only the library and the libFuzzer targets (clang)" OFF)

add_compile_options(-Wall -Wextra)
# No fused multiply-add contraction: an image is the same bits whatever instruction set the
# code below is compiled for (and SIMD lanes keep giving the scalar code's bits).
add_compile_options(-ffp-contract=off)

# The instruction set of adaptrace's own code (Embree picks its own kernels at run time):
#   auto       x86-64-v3 (AVX2) when the building machine has it, else the compiler's default
#   x86-64-v3  AVX2, BMI2, ... (Haswell / Zen and later): the shading loops go 8 floats wide
#   native     everything the building machine has
#   default    the compiler's default (baseline x86-64: SSE2): a binary for any x86-64 machine
# Images are the same bits under all of them (docs/benchmarks.md).
set(ADAPTRACE_CPU auto CACHE STRING "Instruction set of adaptrace's code: auto, x86-64-v3, native, default")
set_property(CACHE ADAPTRACE_CPU PROPERTY STRINGS auto x86-64-v3 native default)
set(adaptrace_march "")
if(ADAPTRACE_CPU STREQUAL "auto")
  if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
    include(CheckCXXSourceRuns)
    # AVX2 + FMA + BMI2 together mean a CPU of x86-64-v3's generation (clang 14 does not
    # know the level's name in __builtin_cpu_supports).
    check_cxx_source_runs([[
      int main() {
        __builtin_cpu_init();
        return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                       __builtin_cpu_supports("bmi2") ? 0 : 1;
      }]] ADAPTRACE_BUILD_MACHINE_HAS_X86_64_V3)
    if(ADAPTRACE_BUILD_MACHINE_HAS_X86_64_V3)
      set(adaptrace_march x86-64-v3)
    endif()
  endif()
elseif(ADAPTRACE_CPU MATCHES "^(x86-64-v3|native)$")
  set(adaptrace_march ${ADAPTRACE_CPU})
elseif(NOT ADAPTRACE_CPU STREQUAL "default")
  message(FATAL_ERROR "ADAPTRACE_CPU must be auto, x86-64-v3, native or default, not '${ADAPTRACE_CPU}'")
endif()
if(adaptrace_march)
  add_compile_options(-march=${adaptrace_march})
  message(STATUS "adaptrace: compiled for -march=${adaptrace_march}; the binaries need such a CPU "
                 "(-DADAPTRACE_CPU=default builds for any x86-64)")
else()
  message(STATUS "adaptrace: compiled for the compiler's default instruction set")
endif()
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
# Header-only: Boost.Random's Sobol direction numbers (Joe and Kuo's tables).
find_package(Boost REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

# The renderer library: everything the CLI, the tests and the benchmarks share.
file(GLOB_RECURSE ADAPTRACE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/adaptrace/*.cpp)
# The report's CSS and JavaScript (src/adaptrace/report/assets/) are compiled in: each file
# becomes a generated .cpp holding its bytes (cmake/embed_asset.cmake; names in assets.h).
file(GLOB ADAPTRACE_ASSETS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/adaptrace/report/assets/*)
foreach(asset IN LISTS ADAPTRACE_ASSETS)
  get_filename_component(asset_name ${asset} NAME)
  set(asset_source ${CMAKE_BINARY_DIR}/generated/assets/${asset_name}.cpp)
  add_custom_command(OUTPUT ${asset_source}
    COMMAND ${CMAKE_COMMAND} -DINPUT=${asset} -DOUTPUT=${asset_source}
            -P ${CMAKE_SOURCE_DIR}/cmake/embed_asset.cmake
    DEPENDS ${asset} ${CMAKE_SOURCE_DIR}/cmake/embed_asset.cmake
    COMMENT "Embedding ${asset_name}" VERBATIM)
  list(APPEND ADAPTRACE_SOURCES ${asset_source})
endforeach()
set(adaptrace_has_mpi OFF)
if(ADAPTRACE_MPI AND NOT ADAPTRACE_FUZZ)
  find_package(MPI COMPONENTS C)
  if(MPI_C_FOUND)
    set(adaptrace_has_mpi ON)
  endif()
endif()
# distributed/mpi_*.cpp need <mpi.h>; distributed/single_process.cpp stands in without it.
if(adaptrace_has_mpi)
  list(FILTER ADAPTRACE_SOURCES EXCLUDE REGEX "/distributed/single_process\\.cpp$")
  message(STATUS "adaptrace: MPI support on (${MPI_C_LIBRARIES})")
else()
  list(FILTER ADAPTRACE_SOURCES EXCLUDE REGEX "/distributed/mpi_[^/]*\\.cpp$")
  message(STATUS "adaptrace: MPI support off")
endif()
add_library(adaptrace_core STATIC ${ADAPTRACE_SOURCES})
target_include_directories(adaptrace_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(adaptrace_core
  PUBLIC TBB::tbb fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE embree OpenEXR::OpenEXR assimp::assimp PkgConfig::STB Boost::headers)
if(adaptrace_has_mpi)
  target_link_libraries(adaptrace_core PRIVATE MPI::MPI_C)
  target_compile_definitions(adaptrace_core PUBLIC ADAPTRACE_HAS_MPI=1)
endif()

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
