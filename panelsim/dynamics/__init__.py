"""The body's own degrees of freedom: today the forward swimming equation of the virtual body
(:mod:`.forward`)."""
