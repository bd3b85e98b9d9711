"""Turning a user's path argument into a ``Path``, or saying why it is not one."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from papa_analysis.errors import InputError


def as_path(value: Any, what: str) -> Path:
    """``value`` as a :class:`~pathlib.Path`; :class:`InputError` naming ``what`` otherwise.

    Examples
    --------
    >>> as_path("my-study", "dataset folder").name
    'my-study'
    >>> as_path(None, "dataset folder")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: expected a dataset folder path, got None
    """
    if not isinstance(value, str | os.PathLike) or str(value) == "":
        raise InputError(f"expected a {what} path, got {value!r}")
    return Path(value)
