"""Saying so when an analysis leaves a whole session, pair or actor out.

A valid dataset may hold a session an analysis cannot use: one with only practice blocks, a
pair without a single pick-up, an actor whose hand was never tracked. The analysis then goes
on without it, and says so twice: in its own output (a note, a ``note`` column) and as a
:class:`~papa_analysis.errors.LeftOutWarning`, which the report gathers in its warnings
section. A user who wants every session used can turn the warning into an error.
"""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence

import pandas as pd

from papa_analysis.errors import LeftOutWarning, NotIdentifiableError

#: Units named in one message; the rest are counted.
SHOWN = 10
#: Why an analysis of a pair leaves a one-person session out.
ONE_ACTOR = "one actor: blocks.actor_B is empty, and this analysis needs two"


def warn_left_out(
    analysis: str, unit: str, names: Iterable[object], why: str, *, stacklevel: int = 3
) -> str | None:
    """Warn that ``analysis`` left the units ``names`` out, and return the message.

    Parameters
    ----------
    analysis : str
        What left them out (e.g. ``"division of labour"``), the message's first words.
    unit : str
        What a name is (``"session"``, ``"pair"``, ``"actor"``).
    names : iterable
        The units left out; nothing is said when it is empty.
    why : str
        The reason, e.g. ``"no experimental block"``.
    stacklevel : int, default 3
        Passed to :func:`warnings.warn`; the default points at the caller's caller, the
        user's call of the analysis.

    Returns
    -------
    str or None
        The message warned (for the analysis's own notes), or None when ``names`` is empty.

    Examples
    --------
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     message = warn_left_out("demo", "session", ["S2"], "no experimental block")
    >>> message
    'demo: 1 session(s) left out (no experimental block): S2'
    >>> caught[0].category.__name__
    'LeftOutWarning'
    """
    names = [str(name) for name in names]
    if not names:
        return None
    shown = ", ".join(names[:SHOWN])
    if len(names) > SHOWN:
        shown += f" and {len(names) - SHOWN} more"
    message = f"{analysis}: {len(names)} {unit}(s) left out ({why}): {shown}"
    warnings.warn(message, LeftOutWarning, stacklevel=stacklevel)
    return message


def sessions_without_phase(
    blocks: pd.DataFrame, phases: Sequence[str], among: Iterable[object] | None = None
) -> list[str]:
    """Sessions none of whose blocks has one of ``phases``, sorted.

    Parameters
    ----------
    blocks : pandas.DataFrame
        The blocks table (``session_id``, ``phase``).
    phases : sequence of str
        The phases an analysis keeps.
    among : iterable, optional
        The sessions to look at (default: every session of ``blocks``); a session of
        ``among`` without any block counts as without the phases.

    Returns
    -------
    list of str
        Their ids.

    Examples
    --------
    >>> blocks = pd.DataFrame({"session_id": ["S1", "S2"], "phase": ["experimental", "practice"]})
    >>> sessions_without_phase(blocks, ["experimental"])
    ['S2']
    """
    ids = blocks["session_id"].astype(str)
    wanted = set(ids) if among is None else {str(s) for s in among}
    kept = set(ids[blocks["phase"].isin(list(phases)).to_numpy()])
    return sorted(wanted - kept)


def no_block(phases: Sequence[str]) -> str:
    """The reason a session without a block of ``phases`` is left out, for the message.

    Examples
    --------
    >>> no_block(["experimental"])
    'no experimental block'
    """
    return f"no {' or '.join(map(str, phases))} block"


def one_person_sessions(blocks: pd.DataFrame) -> list[str]:
    """Sessions with a block that has no actor on side B (a one-person task), sorted.

    Parameters
    ----------
    blocks : pandas.DataFrame
        The blocks table (``session_id``, ``actor_B``).

    Returns
    -------
    list of str
        Their ids.

    Examples
    --------
    >>> blocks = pd.DataFrame({"session_id": ["S1", "S2"], "actor_B": ["P2", None]})
    >>> one_person_sessions(blocks)
    ['S2']
    """
    alone = blocks["actor_B"].isna().to_numpy()
    return sorted(set(blocks["session_id"].astype(str)[alone]))


def pair_blocks(blocks: pd.DataFrame, analysis: str) -> pd.DataFrame:
    """The blocks of the sessions with two actors, for an analysis of pairs.

    A session with a one-person block (``actor_B`` empty) is left out, and
    :func:`warn_left_out` says so; when no session is left the analysis cannot run.

    Parameters
    ----------
    blocks : pandas.DataFrame
        The blocks table (``session_id``, ``actor_B``).
    analysis : str
        The analysis, named in the warning and the error.

    Returns
    -------
    pandas.DataFrame
        The rows of ``blocks`` of two-actor sessions.

    Raises
    ------
    NotIdentifiableError
        When every session has one actor: "<analysis> needs two actors: ...".

    Examples
    --------
    >>> blocks = pd.DataFrame({"session_id": ["S1"], "actor_B": ["P2"]})
    >>> len(pair_blocks(blocks, "division of labour"))
    1
    """
    alone = one_person_sessions(blocks)
    if not alone:
        return blocks
    kept = blocks[~blocks["session_id"].astype(str).isin(alone)]
    if kept.empty:
        raise NotIdentifiableError(
            f"{analysis} needs two actors: every session has one (blocks.actor_B is empty)"
        )
    warn_left_out(analysis, "session", alone, ONE_ACTOR, stacklevel=4)
    return kept
