# Core types: the messages agents and the world exchange, the channel parameters, the build's
# version. Eigen only.
swarmnav_library(swarmnav_core core Eigen3::Eigen)
set(version_cpp ${CMAKE_CURRENT_BINARY_DIR}/generated/version.cpp)
add_custom_target(swarmnav_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${version_cpp} -DVERSION=${PROJECT_VERSION}
          -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${version_cpp}
  COMMENT "Version and git commit")
target_sources(swarmnav_core PRIVATE ${version_cpp})
add_dependencies(swarmnav_core swarmnav_version)
