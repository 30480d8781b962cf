"""Independent high-precision references for the theory core (mpmath), written from the paper, not the code."""
