"""panelsim.body."""
