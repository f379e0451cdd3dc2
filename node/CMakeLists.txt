# The agent side of a Bus: AgentNode (outdoor) and IndoorNode run one agent's algorithm on what its
# bus delivers, through the injected channel model. No DDS: the same node runs over MemoryBus.
swarmnav_library(swarmnav_node node swarmnav_agent swarmnav_transport)
