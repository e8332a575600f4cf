cmake_minimum_required(VERSION 3.20)
project(craterlab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# Portable optimisation target: x86-64-v3 (AVX2/FMA, Haswell and later), not -march=native,
# so a build is the same binary on every CI and user machine of this class. No -ffast-math:
# results must be bit-identical run to run and thread count to thread count.
set(CRATERLAB_ARCH "x86-64-v3" CACHE STRING "value for -march")
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
add_compile_options(-Wall -Wextra -march=${CRATERLAB_ARCH} -ffp-contract=off)

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.2 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(GTest REQUIRED)

execute_process(COMMAND git rev-parse --short HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE CRATERLAB_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT CRATERLAB_COMMIT)
  set(CRATERLAB_COMMIT "unknown")
else()
  # Uncommitted changes at configure time are marked: results and checkpoints carry this.
  execute_process(COMMAND git diff --quiet HEAD -- . WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                  RESULT_VARIABLE CRATERLAB_DIRTY ERROR_QUIET)
  if(CRATERLAB_DIRTY)
    set(CRATERLAB_COMMIT "${CRATERLAB_COMMIT}-dirty")
  endif()
  # Configure again whenever HEAD moves (a commit, a checkout), so that an incremental build
  # does not stamp new code with the commit of its first configure.
  if(EXISTS ${CMAKE_SOURCE_DIR}/.git/logs/HEAD)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/.git/logs/HEAD)
  endif()
endif()

enable_testing()
add_subdirectory(analysis)
add_subdirectory(engine)
add_subdirectory(db)
add_subdirectory(sweep)
add_subdirectory(bench)
add_subdirectory(tests)
