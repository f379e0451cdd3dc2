find_package(GTest REQUIRED)
include(GoogleTest)
# Every tests/<folder>/<name>_test.cpp is one executable. Folder `integration` gets the label
# `integration` (real processes, slower); folder `netns` the label `netns` (network namespaces:
# needs root, a test that cannot make them reports itself skipped); every other folder gets `unit`.
file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(folder ${dir} NAME)
  file(GLOB test_srcs CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  set(skip_regex "")
  if(folder STREQUAL "integration")
    set(label integration)
  elseif(folder STREQUAL "netns")
    set(label netns)
    set(skip_regex "\\[  SKIPPED \\]")
  else()
    set(label unit)
  endif()
  foreach(src ${test_srcs})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${SWARMNAV_WARNINGS})
    target_link_libraries(${name} PRIVATE swarmnav_tools
                          GTest::gtest GTest::gtest_main GTest::gmock)
    target_compile_definitions(${name} PRIVATE
      SWARMNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SWARMNAV_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
    # Tests that run the executables need them built from the same sources.
    add_dependencies(${name} swarmnav swarmnav-agent swarmnav-sim swarmnav-discovery)
    if(skip_regex)
      # GTEST_SKIP prints "[  SKIPPED ]": ctest then reports the test as skipped, not passed.
      gtest_discover_tests(${name} TEST_PREFIX "${folder}." PROPERTIES LABELS ${label}
                           SKIP_REGULAR_EXPRESSION "${skip_regex}" DISCOVERY_TIMEOUT 60)
    elseif(name STREQUAL "dds_security_test" OR name STREQUAL "dds_pause_test")
      # Secure runs discover by SIMPLE unicast to the well-known ports of participant ids 0..N+2
      # (process/security.hpp); another run on the host at the same time takes those ports and the
      # secure run's participants then miss each other. Pause runs over DDS are not reliable under
      # load yet (docs/RELIABILITY.md "Pauses"). So these run alone.
      gtest_discover_tests(${name} TEST_PREFIX "${folder}." PROPERTIES LABELS ${label} RUN_SERIAL TRUE
                           DISCOVERY_TIMEOUT 60)
    else()
      gtest_discover_tests(${name} TEST_PREFIX "${folder}." PROPERTIES LABELS ${label}
                           DISCOVERY_TIMEOUT 60)
    endif()
  endforeach()
endforeach()

# The installed package: cmake --install into a fresh prefix, a consumer project built with
# find_package(swarmnav CONFIG), the installed executables run from the prefix (tests/install/).
add_test(NAME install.PackageBuildsAConsumerAndRunsFromThePrefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install.PackageBuildsAConsumerAndRunsFromThePrefix PROPERTIES LABELS integration TIMEOUT 600)

# A hostile participant for the rogue and security tests (tests/integration/dds_rogue_test.cpp,
# dds_security_test.cpp): the generated IDL types and Fast DDS only, no DdsBus.
add_executable(swarmnav-rogue integration/rogue/swarmnav_rogue.cpp)
target_compile_options(swarmnav-rogue PRIVATE ${SWARMNAV_WARNINGS})
target_link_libraries(swarmnav-rogue PRIVATE swarmnav_idl fastrtps fastcdr)
set_target_properties(swarmnav-rogue PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
foreach(rogue_test dds_rogue_test dds_security_test)
  if(TARGET ${rogue_test})
    add_dependencies(${rogue_test} swarmnav-rogue swarmnav-agent swarmnav-sim)
    target_compile_definitions(${rogue_test} PRIVATE SWARMNAV_ROGUE="${CMAKE_BINARY_DIR}/tests/swarmnav-rogue")
  endif()
endforeach()

# Fuzz targets, tests/fuzz/<name>_fuzz.cpp (docs/FUZZING.md). Each is built as <name>_replay, which
# runs its committed corpus tests/fuzz/corpus/<name>/ (seed inputs and the input of every finding)
# as a unit test in this build; with -DSWARMNAV_FUZZ=ON (clang) also as the libFuzzer executable
# <name>_fuzz (`make fuzz`).
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/*_fuzz.cpp)
if(SWARMNAV_FUZZ)
  add_custom_target(fuzz-targets)
endif()
foreach(src ${fuzz_srcs})
  get_filename_component(stem ${src} NAME_WE)
  string(REGEX REPLACE "_fuzz$" "" name ${stem})
  add_executable(${name}_replay ${src} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_compile_options(${name}_replay PRIVATE ${SWARMNAV_WARNINGS})
  target_link_libraries(${name}_replay PRIVATE swarmnav_tools)
  set_target_properties(${name}_replay PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  add_test(NAME fuzz.${name}.ReplaysCorpus COMMAND ${name}_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${name})
  set_tests_properties(fuzz.${name}.ReplaysCorpus PROPERTIES LABELS unit TIMEOUT 120)
  if(SWARMNAV_FUZZ)
    add_executable(${name}_fuzz ${src})
    target_link_libraries(${name}_fuzz PRIVATE swarmnav_tools)
    target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
    set_target_properties(${name}_fuzz PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
    add_dependencies(fuzz-targets ${name}_fuzz)
  endif()
endforeach()
