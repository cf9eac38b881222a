"""panelsim.motion."""
