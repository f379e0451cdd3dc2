# Scenario files (YAML): loading, validation, defaults, and the configurations they give.
swarmnav_library(swarmnav_scenario scenario swarmnav_sim swarmnav_node yaml-cpp fmt::fmt)
