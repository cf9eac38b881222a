"""Exceptions with messages a user can act on."""


class ParameterError(ValueError):
    """An input parameter is outside its allowed range.

    The message names the parameter, its value and the allowed range, on one line.
    """

    def __init__(self, name, value, allowed):
        self.name, self.value, self.allowed = name, value, allowed
        super().__init__(f"invalid {name}={value!r}: allowed {allowed}")


class SolverDivergenceError(RuntimeError):
    """The simulation failed physically (NaN, diverging speed, ...)."""


class NotConvergedError(RuntimeError):
    """The run hit its cycle limit before reaching steady state."""


class BoundaryLayerError(SolverDivergenceError):
    """The boundary layer cannot be marched (no stagnation point on the body, ...)."""
