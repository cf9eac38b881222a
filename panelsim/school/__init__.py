"""panelsim.school."""
