// scenario library: see include/swarmnav/scenario/
