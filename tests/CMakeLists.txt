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
