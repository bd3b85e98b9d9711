"""Exceptions raised by papa-analysis.

Every error a user can cause derives from :class:`PapaError`, so the command line can print
it as one clear message instead of a traceback.
"""

from __future__ import annotations


class PapaError(Exception):
    """Base class of every error caused by input a user gave."""


class InputError(PapaError, ValueError):
    """A function argument (a table, an array, an option) is not what it must be."""


class NotIdentifiableError(PapaError):
    """The data cannot determine a requested quantity (e.g. no passes to cluster)."""


class LeftOutWarning(UserWarning):
    """An analysis left whole units (sessions, pairs, actors) out of its result.

    Raised through :func:`papa_analysis.coverage.warn_left_out`, whose message names the
    analysis, every unit left out and why. The report lists each one in its warnings
    section; ``warnings.simplefilter("error", LeftOutWarning)`` makes a pipeline that must
    use every session stop instead.
    """
