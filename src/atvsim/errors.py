"""The exception family of atvsim.

Every error caused by bad input (a parameter out of range, a malformed file,
an unknown preset) is a :class:`ConfigError`. It subclasses :class:`ValueError`
so that ``except ValueError`` keeps working, and its message is one line that
names the offending field (or file and key), the value, and what is allowed.
"""

from __future__ import annotations

__all__ = ["ConfigError"]


class ConfigError(ValueError):
    """Bad input: a field, a file or an argument that atvsim cannot accept.

    The message (``str(error)``) is one line naming the field, the value and
    what is allowed.
    """
