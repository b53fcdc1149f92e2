"""The exception family of atvsim (every exception the library raises on purpose is here).

- `ConfigError`: bad input (a parameter out of range, a malformed file, an
  unknown preset). It subclasses `ValueError`, and its message is one line
  naming the offending field (or file and key), the value and what is allowed.
  `OutputExistsError` is the case of an output that exists and may not be overwritten;
  `FileKindError` the case of a file of another kind (a sweep file read as a scenario).
- `SimulationError`: the integration failed or produced a non-finite value
  (the message says when and what). It subclasses `RuntimeError`.
"""

from __future__ import annotations

__all__ = ["ConfigError", "FileKindError", "OutputExistsError", "SimulationError"]


class ConfigError(ValueError):
    """Bad input: a field, a file or an argument that atvsim cannot accept.

    The message (``str(error)``) is one line naming the field, the value and
    what is allowed.
    """


class OutputExistsError(ConfigError):
    """An output file exists and overwriting was not allowed (``force=False``)."""


class FileKindError(ConfigError):
    """A file of another kind than expected (a sweep file given as a scenario, or the reverse).

    Attributes
    ----------
    kind : str
        What the file is: ``"scenario"`` or ``"sweep"``.
    """

    def __init__(self, message: str, kind: str) -> None:
        super().__init__(message)
        self.kind = kind


class SimulationError(RuntimeError):
    """The integration failed or produced a non-finite value (the message says when and what)."""
