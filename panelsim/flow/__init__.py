"""panelsim.flow."""
