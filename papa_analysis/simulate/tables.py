"""Turn the kernel's arrays into the dataset's tidy tables (``data_schema/``).

The dtypes are the ones :func:`papa_analysis.io.load_dataset` produces, so a simulated
dataset and the same dataset saved and loaded again compare equal: numbers ``float64``,
integers ``int64``, booleans ``boolean``, text ``string`` — except in frames, where the text
columns are categoricals (few values, many rows).
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES, TARGET_COLORS
from papa_analysis.schema import table_schema
from papa_analysis.simulate import kernel as K

#: Tracked points in stored order (alphabetical, as a sort of the text would give).
POINTS: tuple[str, ...] = ("disc", "hand_A", "hand_B")


def ordered(name: str, columns: dict[str, object]) -> pd.DataFrame:
    """A table of ``name`` with its columns in schema order; every required column present."""
    schema = table_schema(name)
    missing = [c for c in schema.required if c not in columns]
    if missing:
        raise InputError(f"simulate: table {name!r} lacks required columns {missing}")
    names = [c for c in schema.field_names if c in columns]
    return pd.DataFrame({c: columns[c] for c in names})


def _sides(codes: np.ndarray) -> pd.Series:
    text = np.where(codes == 0, "A", np.where(codes == 1, "B", None))
    return pd.Series(pd.array(text, dtype="string"))


def trials_table(
    session_id: str, block: int, schedule: pd.DataFrame, rec: np.ndarray
) -> pd.DataFrame:
    """The trials table of one block from the schedule and the kernel's trial records.

    Returns
    -------
    pandas.DataFrame
        The ``trials`` schema columns: identifiers, ``color``, ``appear_time``, ``disc_x``,
        ``disc_y``, ``outcome`` (placed/timeout) and the logged events ``pickup_side``,
        ``pickup_time``, ``passed``, ``release_time/x/y``, ``receive_side``, ``receive_time``,
        ``place_side``, ``place_time`` (missing when the event did not happen).
    """
    n = len(schedule)
    outcome = np.where(rec[:, K.R_OUTCOME] == 1.0, "timeout", "placed")
    return ordered(
        "trials",
        {
            "session_id": pd.Series(pd.array([session_id] * n, dtype="string")),
            "block": np.full(n, block, dtype=np.int64),
            "trial": schedule["trial"].to_numpy(dtype=np.int64),
            "color": pd.Series(pd.array(schedule["color"].to_numpy(dtype=object), dtype="string")),
            "appear_time": rec[:, K.R_APPEAR],
            "disc_x": schedule["disc_x"].to_numpy(dtype=float),
            "disc_y": schedule["disc_y"].to_numpy(dtype=float),
            "outcome": pd.Series(pd.array(outcome.astype(object), dtype="string")),
            "pickup_side": _sides(rec[:, K.R_PICK_SIDE]),
            "pickup_time": rec[:, K.R_PICK_T],
            "passed": pd.Series(pd.array(rec[:, K.R_PASSED] == 1.0, dtype="boolean")),
            "release_time": rec[:, K.R_REL_T],
            "release_x": rec[:, K.R_REL_X],
            "release_y": rec[:, K.R_REL_Y],
            "receive_side": _sides(rec[:, K.R_RECV_SIDE]),
            "receive_time": rec[:, K.R_RECV_T],
            "place_side": _sides(rec[:, K.R_PLACE_SIDE]),
            "place_time": rec[:, K.R_PLACE_T],
        },
    )


def frames_arrays(
    log_t: np.ndarray, log_trial: np.ndarray, log_pos: np.ndarray, log_holder: np.ndarray
) -> dict[str, np.ndarray]:
    """Long-format frame columns of one block, ordered by trial, point, time.

    Returns
    -------
    dict of numpy.ndarray
        ``trial`` (from 1), ``time``, ``point`` (code into :data:`POINTS`), ``x``, ``y``,
        ``z`` and ``holder`` (code into ``SIDES``, -1 = nobody).
    """
    n = log_t.size
    trial = np.tile(log_trial.astype(np.int64) + 1, 3)
    point = np.repeat(np.arange(3, dtype=np.int8), n)
    # POINTS order: disc, hand_A, hand_B
    x = np.concatenate([log_pos[:, 6], log_pos[:, 0], log_pos[:, 3]])
    y = np.concatenate([log_pos[:, 7], log_pos[:, 1], log_pos[:, 4]])
    z = np.concatenate([np.zeros(n), log_pos[:, 2], log_pos[:, 5]])
    order = np.lexsort((point, trial))  # stable: time order kept within trial and point
    return {
        "trial": trial[order],
        "time": np.tile(log_t, 3)[order],
        "point": point[order],
        "x": x[order],
        "y": y[order],
        "z": z[order],
        "holder": np.tile(log_holder.astype(np.int8), 3)[order],
    }


def frames_table(session_id: str, blocks: list[tuple[int, dict[str, np.ndarray]]]) -> pd.DataFrame:
    """The frames table of one session from its blocks' :func:`frames_arrays`.

    Returns
    -------
    pandas.DataFrame
        The ``frames`` schema columns ``session_id, block, trial, time, point, x, y, z,
        holder``; text columns are categoricals; ``holder`` is missing when nobody holds the
        disc.
    """
    block = np.concatenate([np.full(a["time"].size, b, dtype=np.int64) for b, a in blocks])
    cols = {k: np.concatenate([a[k] for _, a in blocks]) for k in blocks[0][1]}
    n = block.size
    return ordered(
        "frames",
        {
            "session_id": pd.Categorical.from_codes(np.zeros(n, dtype=np.int8), [session_id]),
            "block": block,
            "trial": cols["trial"],
            "time": cols["time"],
            "point": pd.Categorical.from_codes(cols["point"], list(POINTS)),
            "x": cols["x"],
            "y": cols["y"],
            "z": cols["z"],
            "holder": pd.Categorical.from_codes(cols["holder"], list(SIDES)),
        },
    )


def color_codes(colors: pd.Series) -> np.ndarray:
    """Colour letters as indices into ``TARGET_COLORS``."""
    lookup = {c: k for k, c in enumerate(TARGET_COLORS)}
    return np.array([lookup[c] for c in colors], dtype=np.int64)


def concat_tables(parts: list[dict[str, pd.DataFrame]]) -> dict[str, pd.DataFrame]:
    """Concatenate per-session tables; categorical columns keep a categorical union."""
    out = {}
    for name in parts[0]:
        frames = [p[name] for p in parts]
        if len(frames) == 1:
            out[name] = frames[0].reset_index(drop=True)
            continue
        columns = {}
        for col in frames[0].columns:
            first = frames[0][col]
            if isinstance(first.dtype, pd.CategoricalDtype):
                columns[col] = pd.api.types.union_categoricals(
                    [f[col] for f in frames], sort_categories=col != "point"
                )
            else:
                columns[col] = pd.concat([f[col] for f in frames], ignore_index=True)
        out[name] = pd.DataFrame(columns)
    return out
