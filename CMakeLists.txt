# Surefoot: real-time controller daemon for the Unitree Aliengo on collapsing terrain.
cmake_minimum_required(VERSION 3.25)
# C is needed because idlc generates C code that every DDS consumer compiles.
project(surefoot VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SUREFOOT_WERROR "Treat compiler warnings as errors (CI sets this)" OFF)
option(SUREFOOT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SUREFOOT_SANITIZE_THREAD "Build with ThreadSanitizer (not with SUREFOOT_SANITIZE)" OFF)
option(SUREFOOT_BUILD_TESTS "Build the unit and integration tests" ON)
option(SUREFOOT_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(SUREFOOT_NATIVE "Compile for this machine's CPU (-march=native); never for binaries that \
must run elsewhere (the vcan VM's CPU lacks AVX-512)" OFF)

# Warnings apply to the project's own targets only (see surefoot_target_defaults).
set(SUREFOOT_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wconversion
    -Wno-sign-conversion -Wold-style-cast -Wnull-dereference -Wimplicit-fallthrough)
if(SUREFOOT_WERROR)
  list(APPEND SUREFOOT_WARNINGS -Werror)
endif()
if(SUREFOOT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SUREFOOT_SANITIZE_THREAD)
  if(SUREFOOT_SANITIZE)
    message(FATAL_ERROR "SUREFOOT_SANITIZE_THREAD and SUREFOOT_SANITIZE exclude each other")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# No -march=native by default: test binaries also run inside a TCG virtual machine whose CPU lacks
# AVX-512. SUREFOOT_NATIVE (preset release-native) opts in, for benchmarks on this machine.
if(SUREFOOT_NATIVE)
  add_compile_options(-march=native)
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(SurefootHelpers)

# ---- dependencies: all from Debian 12's packages (scripts/bootstrap.sh installs them) ----
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)  # no version: urdfdom's config rejects "3.0"
find_package(yaml-cpp 0.7 REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode>=0.16)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt>=3.11)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
if(SUREFOOT_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
endif()
if(SUREFOOT_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()

# The whole tree is the include root: #include "model/robot_model.h".
set(SUREFOOT_SOURCE_ROOT ${CMAKE_CURRENT_SOURCE_DIR})
set(SUREFOOT_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/config)

# Libraries in dependency order (docs/architecture.md): a folder takes part once it holds code.
foreach(part config model hal estimation terrain mpc wbc probing sim idl daemon client)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/systemd/CMakeLists.txt)
  add_subdirectory(systemd)
endif()
if(SUREFOOT_BUILD_TESTS)
  add_subdirectory(tests)
  add_subdirectory(fuzz)
endif()
if(SUREFOOT_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
