"""Exceptions with messages a user can act on."""


class ParameterError(ValueError):
    """An input parameter is outside its allowed range.

    The message names the parameter, its value and the allowed range, on one line.
    """

    def __init__(self, name, value, allowed):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"invalid {name}={_short_repr(value)}: allowed {allowed}")


def _short_repr(value):
    """repr, with an integer too long for one readable line (or for repr) shown by its size."""
    if isinstance(value, int) and not isinstance(value, bool) and value.bit_length() > 100:
        digits = int(value.bit_length() * 0.30103) + 1     # log10(2): about this many digits
        return f"{'-' if value < 0 else ''}<an integer of about {digits} digits>"
    return repr(value)


class SolverDivergenceError(RuntimeError):
    """The simulation failed physically (NaN, diverging speed, ...)."""


class NotConvergedError(RuntimeError):
    """The run hit its cycle limit before reaching steady state."""


class BoundaryLayerError(SolverDivergenceError):
    """The boundary layer cannot be marched (no stagnation point on the body, ...)."""
