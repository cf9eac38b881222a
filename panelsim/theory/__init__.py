"""panelsim.theory."""
