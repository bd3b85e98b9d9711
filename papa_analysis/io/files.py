"""Single output files (a CSV table, a figure) written whole or not at all.

Each is written to a hidden temporary file beside its destination and renamed over it, so a
crash or a full disk leaves the previous file whole, never half a table.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path

import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import require_frame


def write_atomically(path: str | Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(temporary_path)``, then move that file to ``path`` in one rename.

    Parameters
    ----------
    path : str or Path
        The destination; its folder must exist.
    write : callable
        Writes the whole file to the path it is given.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        If the destination's folder does not exist or is not writable, or ``path`` is a
        folder.

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> write_atomically(folder / "a.txt", lambda p: p.write_text("whole")).read_text()
    'whole'
    """
    path = Path(path)
    if path.is_dir():
        raise InputError(f"{path}: is a folder; give a file name to write")
    if not path.parent.is_dir():
        raise InputError(f"{path}: its folder {path.parent} does not exist")
    try:
        handle, name = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".part", dir=path.parent)
    except OSError as exc:
        raise InputError(f"{path}: cannot write in {path.parent}: {exc.strerror}") from None
    os.close(handle)
    partial = Path(name)
    try:
        write(partial)
        os.chmod(partial, new_mode(0o666))  # mkstemp makes it private (0o600)
        os.replace(partial, path)
    finally:
        partial.unlink(missing_ok=True)
    return path


def write_csv(table: pd.DataFrame, path: str | Path) -> Path:
    """Write ``table`` as CSV (no index) to ``path``, whole or not at all.

    Parameters
    ----------
    table : pandas.DataFrame
        The table.
    path : str or Path
        The destination file.

    Returns
    -------
    Path
        ``path``.

    Examples
    --------
    >>> import tempfile
    >>> out = write_csv(pd.DataFrame({"a": [1, 2]}), Path(tempfile.mkdtemp()) / "t.csv")
    >>> out.read_text().splitlines()
    ['a', '1', '2']
    """
    table = require_frame(table, "table")
    return write_atomically(path, lambda p: table.to_csv(p, index=False))


def new_mode(requested: int) -> int:
    """The mode a new file (``0o666``) or folder (``0o777``) gets: less this process's umask.

    Temporary files and folders are created private; a finished output is given this mode.

    Examples
    --------
    >>> new_mode(0o666) & ~0o666
    0
    """
    umask = os.umask(0)
    os.umask(umask)
    return requested & ~umask
