swarmnav_library(swarmnav_sim sim swarmnav_agent swarmnav_transport Eigen3::Eigen)
