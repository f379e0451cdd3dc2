swarmnav_library(swarmnav_transport transport Eigen3::Eigen)
