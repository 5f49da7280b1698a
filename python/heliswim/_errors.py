"""heliswim's exceptions. Every message names the offending input or says
what failed, exactly as the CLI prints it (the CLI exits with status 2)."""


class HeliswimError(Exception):
    """Base class of every error heliswim raises."""


class ConfigError(HeliswimError, ValueError):
    """Invalid input: a config value, a keyword argument, a file heliswim
    reads. The message names the field (e.g. ``tail.radius``)."""


class ResourceError(HeliswimError, MemoryError):
    """A problem refused as too large: its estimated memory is above the
    limit (``--max-memory``; default 80 % of the available memory). Coarsen
    the mesh or raise the limit."""


class SolverError(HeliswimError, RuntimeError):
    """A computation that failed: no convergence, a singular system, a
    non-finite result, or the swimmer touching a wall or leaving its channel."""


class OutputError(HeliswimError, OSError):
    """Writing a result (CSV, plot, VTK, report folder) failed."""
