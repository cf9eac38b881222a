"""panelsim.dynamics."""
