# The algorithms (chapters 3-5): inputs in, outputs out; no transport, clock, files or threads.
swarmnav_library(swarmnav_agent agent swarmnav_core)
