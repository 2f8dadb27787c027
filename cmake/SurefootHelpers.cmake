# Small helpers shared by every folder's CMakeLists.txt.

# Warnings, include root and C++20 for one of the project's own targets.
function(surefoot_target_defaults target)
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:${SUREFOOT_WARNINGS}>)
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()

# surefoot_add_library(NAME SOURCES a.cc b.cc DEPS lib1 lib2)
# One folder, one library: target surefoot_<NAME>, alias surefoot::<NAME>.
function(surefoot_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(surefoot_${name} STATIC ${ARG_SOURCES})
  add_library(surefoot::${name} ALIAS surefoot_${name})
  target_include_directories(surefoot_${name} PUBLIC $<BUILD_INTERFACE:${SUREFOOT_SOURCE_ROOT}>)
  target_link_libraries(surefoot_${name} PUBLIC ${ARG_DEPS})
  set_target_properties(surefoot_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  surefoot_target_defaults(surefoot_${name})
endfunction()

# surefoot_add_gtest(NAME SOURCES a_test.cc DEPS surefoot::model LABELS model [TIMEOUT s])
# Registers each test case with CTest (gtest_discover_tests), labelled by folder, so that
# `ctest -L model` runs one part. Tests run from the source root so that config/ paths resolve.
function(surefoot_add_gtest name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${SUREFOOT_SOURCE_ROOT})
  target_compile_definitions(${name} PRIVATE SUREFOOT_SOURCE_DIR="${SUREFOOT_SOURCE_ROOT}"
                                             SUREFOOT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  surefoot_target_defaults(${name})
  include(GoogleTest)
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${SUREFOOT_SOURCE_ROOT}
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# surefoot_add_benchmark(NAME SOURCES bench_x.cc DEPS ...)
function(surefoot_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark Threads::Threads)
  target_compile_definitions(${name} PRIVATE SUREFOOT_SOURCE_DIR="${SUREFOOT_SOURCE_ROOT}")
  surefoot_target_defaults(${name})
endfunction()
