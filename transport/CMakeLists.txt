swarmnav_library(swarmnav_transport transport Eigen3::Eigen)
# The Fast DDS bus lives outside src/ (globbed recursively) so that it is built only with DDS.
if(SWARMNAV_WITH_DDS)
  file(GLOB dds_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/dds/*.cpp)
  target_sources(swarmnav_transport PRIVATE ${dds_srcs})
  target_link_libraries(swarmnav_transport PUBLIC swarmnav_idl fastrtps fastcdr)
  target_compile_definitions(swarmnav_transport
    PUBLIC SWARMNAV_WITH_DDS=1
    PRIVATE SWARMNAV_PROFILES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/profiles")
endif()
