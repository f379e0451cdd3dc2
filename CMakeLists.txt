cmake_minimum_required(VERSION 3.24)
project(swarmnav VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(SWARMNAV_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SWARMNAV_BUILD_BENCH "Build the Google Benchmark executables" ON)
option(SWARMNAV_FUZZ "Build the libFuzzer targets <name>_fuzz (clang; every library instrumented with ASan, UBSan \
and coverage; docs/FUZZING.md)" OFF)
if(SWARMNAV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SWARMNAV_FUZZ=ON needs clang (libFuzzer), got ${CMAKE_CXX_COMPILER_ID}: "
                        "configure with CXX=clang++ (make fuzz does)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(SWARMNAV_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-unused-parameter)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
# swarmnav_install(TARGET): installed and exported as swarmnav::<name without "swarmnav_">.
function(swarmnav_install name)
  string(REPLACE "swarmnav_" "" short ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${short})
  add_library(swarmnav::${short} ALIAS ${name})
  install(TARGETS ${name} EXPORT swarmnavTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# swarmnav_library(NAME DIR [DEPS ...]): one static library per top-level folder, sources globbed
# from DIR/src, public headers in DIR/include.
function(swarmnav_library name dir)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/src/*.cpp)
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/${dir}/include>
                                            $<INSTALL_INTERFACE:include>)
  target_compile_options(${name} PRIVATE ${SWARMNAV_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARGN})
  swarmnav_install(${name})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# Layers, bottom up; each library links only the layers below it (docs/DESIGN.md "Layers").
add_subdirectory(core)
add_subdirectory(agent)
add_subdirectory(idl)
add_subdirectory(transport)
add_subdirectory(node)
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(process)
add_subdirectory(tools)

# The installable package: headers, static libraries, executables, QoS profiles and a CMake package
# (find_package(swarmnav CONFIG) gives swarmnav::core, swarmnav::agent, ..., swarmnav::tools).
install(FILES ${PROJECT_SOURCE_DIR}/transport/profiles/loopback.xml ${PROJECT_SOURCE_DIR}/transport/profiles/lan.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/swarmnav/profiles)
install(EXPORT swarmnavTargets NAMESPACE swarmnav:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swarmnav)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/swarmnavConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/swarmnavConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swarmnav PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/swarmnavConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/swarmnavConfig.cmake ${CMAKE_BINARY_DIR}/swarmnavConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/swarmnav)

if(SWARMNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SWARMNAV_BUILD_BENCH)
  add_subdirectory(bench)
endif()
