swarmnav_library(swarmnav_agent agent swarmnav_transport Eigen3::Eigen)
