"""panelsim.study."""
