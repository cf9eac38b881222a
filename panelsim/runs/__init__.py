"""panelsim.runs."""
