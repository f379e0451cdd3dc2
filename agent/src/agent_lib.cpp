// agent library: see include/swarmnav/agent/
