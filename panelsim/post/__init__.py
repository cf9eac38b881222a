"""panelsim.post."""
