swarmnav_library(swarmnav_sim sim swarmnav_agent swarmnav_transport Eigen3::Eigen)
# swarmnav-sim: the world in its own process over Fast DDS.
if(SWARMNAV_WITH_DDS)
  add_executable(swarmnav-sim sim_main.cpp)
  target_compile_options(swarmnav-sim PRIVATE ${SWARMNAV_WARNINGS})
  target_link_libraries(swarmnav-sim PRIVATE swarmnav_tools swarmnav_sim swarmnav_transport
                        CLI11::CLI11 spdlog::spdlog)
endif()
