cmake_minimum_required(VERSION 3.22)
project(ParallaxGuidedRenderer LANGUAGES C CXX)

# Release by default: the renderer and the guiding fit are meant to be fast.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(PG_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PG_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)

option(PG_FUZZ "Build the libFuzzer targets in tools/fuzz (needs clang)" OFF)

if(PG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PG_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  # Libraries get coverage instrumentation; only the targets link the fuzzer's main().
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PG_SANITIZE)
  # Every finding is fatal so that a test that trips a sanitizer fails.
  # Line tables are enough for the sanitizers' stack traces (file:line per frame) and much
  # cheaper to compile and link than full debug information.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      $<IF:$<CXX_COMPILER_ID:Clang>,-gline-tables-only,-g1>)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

# Value-safe floating point everywhere (STYLE.md 10): no -ffast-math, no FMA contraction
# differences between translation units that tests compare bit for bit. SSE4.1 is the SIMD
# baseline of the guiding library; wider ISAs are compiled per translation unit and chosen at
# run time.
add_compile_options(-Wall -Wextra -Wno-unused-parameter -ffp-contract=off -msse4.1)

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(JPEG REQUIRED)
find_package(Imath REQUIRED)
find_package(pugixml REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(ZLIB REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
# Vulkan: headers only at link time. host/vulkan/vulkan_api.cpp opens the loader (libvulkan.so.1)
# with dlopen, so that programs start (and the CPU backend runs) where Vulkan is not installed.
find_package(Vulkan REQUIRED)
# SPIRV-Tools' optimizer (Debian: spirv-tools) specializes shaders before the driver compiles
# them (host/vulkan/spirv_specialization.h).
find_package(SPIRV-Tools-opt REQUIRED)

# --- shaders/: every shaders/**/*.comp compiled to SPIR-V and embedded (pg_shaders) -----------
include(cmake/pg_shaders.cmake)

# --- guiding/: the mixture and field library (std, GLM and SIMD intrinsics only) -----------
file(GLOB_RECURSE PG_GUIDING_SOURCES CONFIGURE_DEPENDS guiding/*.cpp)
add_library(pg_guiding STATIC ${PG_GUIDING_SOURCES})
target_include_directories(pg_guiding PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(pg_guiding PUBLIC glm::glm Threads::Threads)

# --- scenes/: in-memory scene model, Mitsuba loader, mesh and image readers ----------------
file(GLOB_RECURSE PG_SCENES_SOURCES CONFIGURE_DEPENDS scenes/*.cpp)
add_library(pg_scenes STATIC ${PG_SCENES_SOURCES})
target_include_directories(pg_scenes PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(pg_scenes PUBLIC glm::glm Threads::Threads
  PRIVATE pugixml::pugixml tinyobjloader::tinyobjloader ZLIB::ZLIB OpenEXR::OpenEXR Imath::Imath
  JPEG::JPEG)

# --- host/: CPU reference renderer (Embree), BSDFs, lights, the Vulkan context (host/vulkan/) --
file(GLOB_RECURSE PG_HOST_SOURCES CONFIGURE_DEPENDS host/*.cpp)
add_library(pg_host STATIC ${PG_HOST_SOURCES})
target_include_directories(pg_host PUBLIC ${CMAKE_SOURCE_DIR})
# The Vulkan commands are pg::vk function pointers (host/vulkan/vulkan_api.h): nothing links
# libvulkan, a call to a global vk* prototype fails to link.
target_link_libraries(pg_host PUBLIC pg_scenes pg_guiding pg_shaders embree Threads::Threads
  Vulkan::Headers ${CMAKE_DL_LIBS}
  # host/film_shard_file.cpp: shard EXRs with UINT channels and header attributes.
  PRIVATE OpenEXR::OpenEXR Imath::Imath SPIRV-Tools-opt)

# --- tools/: one executable per tools/*.cpp ------------------------------------------------
file(GLOB PG_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cpp)
set(PG_TOOL_TARGETS "")
foreach(tool_source ${PG_TOOL_SOURCES})
  get_filename_component(tool_name ${tool_source} NAME_WE)
  add_executable(${tool_name} ${tool_source})
  target_link_libraries(${tool_name} PRIVATE pg_host)
  list(APPEND PG_TOOL_TARGETS ${tool_name})
endforeach()
# merge sets OpenEXR's thread pool (the shards' ZIP decoding on all cores).
target_link_libraries(merge PRIVATE OpenEXR::OpenEXR)

# --- tests/: one GoogleTest executable per folder tests/<area>/ (named <area>_tests) --------
if(PG_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB PG_TEST_AREAS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*)
  foreach(area_dir ${PG_TEST_AREAS})
    if(IS_DIRECTORY ${area_dir})
      get_filename_component(area ${area_dir} NAME)
      file(GLOB area_sources CONFIGURE_DEPENDS ${area_dir}/*.cpp)
      if(area_sources)
        add_executable(${area}_tests ${area_sources})
        target_include_directories(${area}_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
        # The test sources themselves at -O1 (the last -O wins): what they test, the libraries,
        # keeps the build type's optimisation, while GoogleTest's macros and the tests' setup
        # compile in about half the time of -O3 (the suite's build is mostly test sources).
        # Value-safe floating point (-ffp-contract=off, no fast-math) gives the same results at
        # any optimisation level, so bit-for-bit comparisons are unaffected.
        target_compile_options(${area}_tests PRIVATE -O1)
        # GCC 12 reports libstdc++'s own std::string concatenations (char_traits.h:431) as
        # -Warray-bounds, -Wrestrict or -Wstringop-overflow violations in these sources once
        # the precompiled header below is used (GCC's known false positives in inlined
        # std::string code, e.g. bugs 105329 and 105651): silenced for the tests only.
        if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
          target_compile_options(${area}_tests PRIVATE -Wno-array-bounds -Wno-restrict
                                                       -Wno-stringop-overflow)
        endif()
        # GoogleTest and the standard headers most test sources include, parsed once: the first
        # test program builds the precompiled header and the others reuse it (their flags and
        # definitions are the same).
        if(NOT pg_pch_tests)
          target_precompile_headers(${area}_tests PRIVATE <gtest/gtest.h> <gmock/gmock.h>
            <algorithm> <cmath> <cstdio> <cstring> <filesystem> <fstream> <functional> <limits>
            <random> <sstream> <string> <vector> <glm/glm.hpp>)
          set(pg_pch_tests ${area}_tests)
        else()
          target_precompile_headers(${area}_tests REUSE_FROM ${pg_pch_tests})
        endif()
        target_link_libraries(${area}_tests PRIVATE pg_host GTest::gtest GTest::gtest_main)
        target_compile_definitions(${area}_tests PRIVATE
          PG_SOURCE_DIR="${CMAKE_SOURCE_DIR}" PG_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
          PG_BINARY_DIR="${CMAKE_BINARY_DIR}")
        # Some tests run the command-line tools (compare, pg_train, ...): build them first.
        if(PG_TOOL_TARGETS)
          add_dependencies(${area}_tests ${PG_TOOL_TARGETS})
        endif()
        # LABELS: `ctest -L vulkan` selects one area (tools/setup.sh runs the Vulkan tests of the
        # sanitizer build with their own environment). A test of another area that renders on
        # the Vulkan path (its suite or test name says Vulkan: AcceptanceGridVulkan.*,
        # *.VulkanRenders...) is labelled vulkan too, so that it runs in that environment.
        if(area STREQUAL "vulkan")
          gtest_discover_tests(${area}_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
            DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS vulkan)
        else()
          gtest_discover_tests(${area}_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
            TEST_FILTER "-*Vulkan*.*:*.Vulkan*"
            DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${area})
          gtest_discover_tests(${area}_tests WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
            TEST_FILTER "*Vulkan*.*:*.Vulkan*"
            DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS vulkan)
        endif()
      endif()
    endif()
  endforeach()
endif()

# --- tools/fuzz/: libFuzzer targets for every reader of outside data (PG_FUZZ=ON) ------------
if(PG_FUZZ)
  file(GLOB PG_FUZZ_SOURCES CONFIGURE_DEPENDS tools/fuzz/fuzz_*.cpp)
  foreach(fuzz_source ${PG_FUZZ_SOURCES})
    get_filename_component(fuzz_name ${fuzz_source} NAME_WE)
    add_executable(${fuzz_name} ${fuzz_source})
    target_link_libraries(${fuzz_name} PRIVATE pg_scenes pg_guiding)
    target_link_options(${fuzz_name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

# --- tools/slurm/: the job-array scripts on a one-node Slurm cluster the test starts -----------
# (needs root and the slurm-wlm and munge packages; skipped with exit code 77 otherwise)
if(PG_BUILD_TESTS)
  add_test(NAME slurm_local_cluster
    COMMAND bash ${CMAKE_SOURCE_DIR}/tools/slurm/test_local_cluster.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(slurm_local_cluster PROPERTIES LABELS slurm SKIP_RETURN_CODE 77
    TIMEOUT 600)
endif()
