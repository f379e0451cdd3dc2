swarmnav_library(swarmnav_agent agent swarmnav_transport Eigen3::Eigen)
# swarmnav-agent: one agent in its own process over Fast DDS.
if(SWARMNAV_WITH_DDS)
  add_executable(swarmnav-agent agent_main.cpp)
  target_compile_options(swarmnav-agent PRIVATE ${SWARMNAV_WARNINGS})
  target_link_libraries(swarmnav-agent PRIVATE swarmnav_tools swarmnav_agent swarmnav_transport
                        CLI11::CLI11 spdlog::spdlog)
endif()
