// sim library: see include/swarmnav/sim/
