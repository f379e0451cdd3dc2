# The world: dynamics, maps, sensing, metrics, the sim nodes, the in-process runners and the
# run-folder writer.
swarmnav_library(swarmnav_sim sim swarmnav_agent swarmnav_node swarmnav_transport nlohmann_json::nlohmann_json)
