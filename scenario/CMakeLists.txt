swarmnav_library(swarmnav_scenario scenario swarmnav_agent swarmnav_sim yaml-cpp fmt::fmt)
