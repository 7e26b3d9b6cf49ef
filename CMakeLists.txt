cmake_minimum_required(VERSION 3.22)
project(rbpf_explore VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(NOT DEFINED CMAKE_CXX_STANDARD)
  set(CMAKE_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(RBPF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RBPF_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(RBPF_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(RBPF_WERROR "Treat warnings as errors" OFF)
option(RBPF_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; ASan + UBSan)" OFF)

if(RBPF_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

if(RBPF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "RBPF_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

# The version recorded in every study run: the project version and the commit it was built from
# (refreshed when HEAD moves).
set(RBPF_VERSION "${PROJECT_VERSION}")
find_package(Git QUIET)
if(GIT_FOUND AND EXISTS "${PROJECT_SOURCE_DIR}/.git")
  execute_process(COMMAND "${GIT_EXECUTABLE}" rev-parse --short=10 HEAD
    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}" OUTPUT_VARIABLE rbpf_commit
    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rbpf_git_rc)
  if(rbpf_git_rc EQUAL 0 AND rbpf_commit)
    set(RBPF_VERSION "${PROJECT_VERSION}+g${rbpf_commit}")
  endif()
  foreach(f .git/HEAD .git/logs/HEAD)
    if(EXISTS "${PROJECT_SOURCE_DIR}/${f}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/${f}")
    endif()
  endforeach()
endif()

add_subdirectory(stats)
add_subdirectory(mapper)
add_subdirectory(sim)
add_subdirectory(exploration)
add_subdirectory(loop)
add_subdirectory(study)
if(RBPF_FUZZ)
  add_subdirectory(tests/fuzz)
else()
  add_subdirectory(apps)
endif()

include(cmake/Install.cmake)

if(RBPF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
