"""Checks of function arguments, shared by every module: scalars, tables and random state.

One place decides what counts as an integer, a number, a table with the right columns and a
random seed, so every public function accepts the same things and says the same thing
when it refuses one.

To Python a boolean is an integer (``True + True == 2``); the scalar checks refuse it,
because a flag passed where a count or a length belongs is a caller's mistake, not a number.

Random state follows scikit-learn: every random function takes ``random_state``, which is an
int (a reproducible seed), a ``numpy.random.Generator`` (used as given, so successive calls
continue its stream) or ``None`` (fresh entropy, not reproducible). A
``numpy.random.SeedSequence`` is accepted too, so a parallel task can pass on the child
stream it was given.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError

RandomState = int | np.random.Generator | np.random.SeedSequence | None
"""What every ``random_state`` argument accepts."""

_RANDOM_STATE_EXPECTED = "a non-negative int, a numpy Generator, a SeedSequence or None"


def is_integer(value: Any) -> bool:
    """Whether ``value`` is an integer (Python or numpy), not a boolean.

    Examples
    --------
    >>> is_integer(3), is_integer(np.int64(3)), is_integer(3.0), is_integer(True)
    (True, True, False, False)
    """
    return isinstance(value, numbers.Integral) and not isinstance(value, bool | np.bool_)


def is_finite_number(value: Any) -> bool:
    """Whether ``value`` is a finite real number (Python or numpy), not a boolean.

    Examples
    --------
    >>> is_finite_number(0.5), is_finite_number(float("nan")), is_finite_number(True)
    (True, False, False)
    """
    return (
        isinstance(value, numbers.Real)
        and not isinstance(value, bool | np.bool_)
        and math.isfinite(value)
    )


def check_integer(value: Any, name: str, *, minimum: int | None = None) -> int:
    """Return ``value`` as an ``int``, else raise :class:`InputError` naming ``name``.

    Parameters
    ----------
    value : Any
        The argument to check; a boolean is refused.
    name : str
        How the message names the argument (e.g. ``"gap_statistic: n_refs"``).
    minimum : int, optional
        The smallest value allowed.

    Returns
    -------
    int
        ``int(value)``.

    Examples
    --------
    >>> check_integer(np.int32(4), "k", minimum=1)
    4
    >>> check_integer(True, "k", minimum=1)
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: k must be an integer >= 1, got True
    """
    if not is_integer(value) or (minimum is not None and value < minimum):
        bound = "" if minimum is None else f" >= {minimum}"
        raise InputError(f"{name} must be an integer{bound}, got {value!r}")
    return int(value)


def check_number(value: Any, name: str) -> float:
    """Return ``value`` as a float if it is a finite real number (not a boolean).

    Examples
    --------
    >>> check_number(-2, "height_exponent")
    -2.0
    >>> check_number(float("nan"), "height_exponent")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: height_exponent must be a finite number, got nan
    """
    if not is_finite_number(value):
        raise InputError(f"{name} must be a finite number, got {value!r}")
    return float(value)


def check_fraction(value: Any, name: str) -> float:
    """Return ``value`` as a float strictly between 0 and 1 (a level or a fraction).

    Examples
    --------
    >>> check_fraction(0.95, "ci_level")
    0.95
    >>> check_fraction(1, "ci_level")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: ci_level must be a number in (0, 1), got 1
    """
    if not (is_finite_number(value) and 0 < value < 1):
        raise InputError(f"{name} must be a number in (0, 1), got {value!r}")
    return float(value)


def check_positive(value: Any, name: str, *, allow_zero: bool = False) -> float:
    """Return ``value`` as a float if it is finite and positive (or zero when allowed).

    Examples
    --------
    >>> check_positive(2, "radius")
    2.0
    >>> check_positive(0.0, "delay", allow_zero=True)
    0.0
    >>> check_positive(-1.0, "radius")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: radius must be a finite number > 0, got -1.0
    """
    ok = is_finite_number(value) and (value >= 0 if allow_zero else value > 0)
    if not ok:
        raise InputError(
            f"{name} must be a finite number {'>=' if allow_zero else '>'} 0, got {value!r}"
        )
    return float(value)


def check_random_state(random_state: Any) -> np.random.Generator:
    """The random generator a ``random_state`` argument stands for.

    Parameters
    ----------
    random_state : int, numpy.random.Generator, numpy.random.SeedSequence or None
        An int or a SeedSequence seeds a new generator (same seed, same numbers); a
        Generator is returned as is (so calls sharing it continue one stream); ``None``
        draws fresh entropy from the operating system (not reproducible).

    Returns
    -------
    numpy.random.Generator

    Raises
    ------
    InputError
        For anything else, including booleans, negative ints, floats and the legacy
        ``numpy.random.RandomState``.

    Examples
    --------
    >>> a, b = check_random_state(7).random(), check_random_state(7).random()
    >>> a == b
    True
    >>> g = np.random.default_rng(0)
    >>> check_random_state(g) is g
    True
    >>> check_random_state(1.5)
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: random_state: expected a non-negative int, ... got 1.5
    """
    if isinstance(random_state, np.random.Generator):
        return random_state
    return np.random.default_rng(seed_sequence(random_state))


def seed_sequence(random_state: Any) -> np.random.SeedSequence:
    """The root ``SeedSequence`` a ``random_state`` stands for, to spawn parallel streams from.

    An int, a SeedSequence or ``None`` map to ``SeedSequence(random_state)`` (a SeedSequence
    is returned as is), so a given int always yields the same children. A Generator is
    advanced by one draw of 63 bits, which becomes the root's entropy: the children are then
    reproducible from the generator's own seed, and a second call continues its stream.

    Examples
    --------
    >>> seed_sequence(3).entropy
    3
    >>> g = np.random.default_rng(0)
    >>> seed_sequence(g).entropy == seed_sequence(np.random.default_rng(0)).entropy
    True
    >>> seed_sequence(-1)
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: random_state: expected a non-negative int, ... got -1
    """
    if isinstance(random_state, np.random.SeedSequence):
        return random_state
    if isinstance(random_state, np.random.Generator):
        return np.random.SeedSequence(int(random_state.integers(2**63)))
    if random_state is None or (is_integer(random_state) and random_state >= 0):
        return np.random.SeedSequence(None if random_state is None else int(random_state))
    raise InputError(f"random_state: expected {_RANDOM_STATE_EXPECTED}, got {random_state!r}")


def check_dims(dims: Any, name: str) -> tuple[str, ...]:
    """Coordinates a speed or distance is taken over: distinct names among x, y, z.

    Examples
    --------
    >>> check_dims(["x", "y"], "dims")
    ('x', 'y')
    >>> check_dims("xy", "dims")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: dims: expected distinct names among 'x', 'y', 'z', got 'xy'
    """
    valid = (
        not isinstance(dims, str)
        and isinstance(dims, Sequence)
        and len(dims) > 0
        and all(isinstance(d, str) for d in dims)
        and set(dims) <= {"x", "y", "z"}
        and len(set(dims)) == len(dims)
    )
    if not valid:
        raise InputError(f"{name}: expected distinct names among 'x', 'y', 'z', got {dims!r}")
    return tuple(dims)


def rows_text(index: pd.Index, limit: int = 5) -> str:
    """Name the first ``limit`` rows of ``index`` for a message.

    Examples
    --------
    >>> rows_text(pd.RangeIndex(8))
    'row(s) 0, 1, 2, 3, 4 and 3 more'
    """
    shown = ", ".join(repr(i) for i in index[:limit])
    more = f" and {len(index) - limit} more" if len(index) > limit else ""
    return f"row(s) {shown}{more}"


def require_frame(obj: object, name: str) -> pd.DataFrame:
    """Return ``obj`` if it is a DataFrame, else raise :class:`InputError` naming it.

    Examples
    --------
    >>> require_frame([1, 2], "trials")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: trials: expected a pandas DataFrame, got list
    """
    if not isinstance(obj, pd.DataFrame):
        raise InputError(f"{name}: expected a pandas DataFrame, got {type(obj).__name__}")
    return obj


def require_columns(table: object, name: str, columns: Sequence[str]) -> pd.DataFrame:
    """Return ``table`` if it is a DataFrame with every column in ``columns``.

    Parameters
    ----------
    table : object
        The argument to check.
    name : str
        How the message names the table (e.g. ``"frames"`` or ``"plot_tree: tree"``).
    columns : sequence of str
        The columns it must have.

    Returns
    -------
    pandas.DataFrame
        ``table``, unchanged.

    Raises
    ------
    InputError
        Naming every missing column and the columns the table has, or a column name that
        is not a string.

    Examples
    --------
    >>> require_columns(pd.DataFrame({"x": [1]}), "frames", ["x", "y"])
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: frames lacks column(s) ['y']; it has ['x']
    """
    frame = require_frame(table, name)
    named = [c for c in columns if not isinstance(c, str)]
    if named:
        # a misplaced table or list here would otherwise fail as "unhashable" in pandas
        raise InputError(
            f"{name}: column names must be strings, got {[type(c).__name__ for c in named]}"
        )
    missing = [c for c in columns if c not in frame.columns]
    if missing:
        raise InputError(
            f"{name} lacks column(s) {missing}; it has {[str(c) for c in frame.columns]}"
        )
    return frame


def finite_column(df: pd.DataFrame, name: str, column: str) -> np.ndarray:
    """Column ``column`` of table ``name`` as floats, every value finite, else InputError.

    Examples
    --------
    >>> finite_column(pd.DataFrame({"y": [1, 2]}), "data", "y")
    array([1., 2.])
    """
    s = df[column]
    if not (pd.api.types.is_numeric_dtype(s) and not pd.api.types.is_bool_dtype(s)):
        first = f" (first value {s.iloc[0]!r})" if len(s) else ""
        raise InputError(f"{name}: column {column!r} must be numeric, got dtype {s.dtype}{first}")
    values = s.to_numpy(dtype=float, na_value=np.nan)
    bad = ~np.isfinite(values)
    if bad.any():
        raise InputError(
            f"{name}: column {column!r} has missing or infinite values at "
            f"{rows_text(df.index[bad])} (values {values[bad][:5].tolist()}); drop or fill them "
            "explicitly before testing"
        )
    return values


def require_instance(obj: object, name: str, kind: type | tuple[type, ...], what: str) -> Any:
    """Return ``obj`` if it is an instance of ``kind``, else :class:`InputError`.

    Parameters
    ----------
    obj : object
        The argument to check.
    name : str
        How the message names the argument (e.g. ``"log_likelihood: design"``).
    kind : type or tuple of type
        The accepted class(es).
    what : str
        What the message says was expected (e.g. ``"a Design from pickup_design"``).

    Examples
    --------
    >>> require_instance(3, "n", int, "an int")
    3
    >>> require_instance(None, "format_analysis: result", int, "a DecisionTreeAnalysis")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: format_analysis: result: expected a ..., got None
    """
    if not isinstance(obj, kind):
        got = "None" if obj is None else type(obj).__name__
        raise InputError(f"{name}: expected {what}, got {got}")
    return obj


def require_dataset(dataset: object, name: str) -> Any:
    """Return ``dataset`` if it looks like a ``papa_analysis.io.Dataset``, else InputError.

    Duck-typed (it has ``frames``, ``trials``, ``geometry`` and ``meta``): this module sits
    below :mod:`papa_analysis.io` in the package's dependency order.

    Examples
    --------
    >>> require_dataset(pd.DataFrame(), "pickup_decisions: dataset")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: pickup_decisions: dataset: expected ..., got DataFrame
    """
    if not all(hasattr(dataset, a) for a in ("frames", "trials", "geometry", "meta")):
        got = "None" if dataset is None else type(dataset).__name__
        raise InputError(
            f"{name}: expected a papa_analysis.io.Dataset (from load_dataset), got {got}"
        )
    return dataset


def check_numbers(value: Any, name: str, *, finite: bool = False) -> float | np.ndarray:
    """``value`` as a float, or as a non-empty float array, if it holds real numbers.

    For the public entry points of the model's equations: a scalar stays a Python float
    (so the scalar equations keep their scalar results), anything else becomes a float
    array; NaN passes (a missing distance gives a missing drive) unless ``finite``.
    Booleans, strings, ``None``, empty, ragged and non-numeric inputs are refused.

    Examples
    --------
    >>> check_numbers(2, "x"), check_numbers([0.5, np.nan], "x")
    (2.0, array([0.5, nan]))
    >>> check_numbers([], "decision_rate: x")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: decision_rate: x: expected a real number or ..., got []
    >>> check_numbers([1.0, np.inf], "alpha", finite=True)
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: alpha must be finite, got [1.0, inf]
    """
    if isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_):
        out: float | np.ndarray = float(value)
    else:
        out = _number_array(value)
        if out is None:
            shown = repr(value) if len(repr(value)) < 60 else type(value).__name__
            raise InputError(
                f"{name}: expected a real number or a non-empty array of them, got {shown}"
            )
    if finite and not np.all(np.isfinite(out)):
        shown = out if np.ndim(out) == 0 else np.ravel(out)[:10].tolist()
        raise InputError(f"{name} must be finite, got {shown}")
    return out


def _number_array(value: Any) -> np.ndarray | None:
    """``value`` as a non-empty float array if it holds only integers or floats, else None."""
    if isinstance(value, str | bytes) or value is None:
        return None
    try:
        arr = np.asarray(value)
    except ValueError:  # a ragged sequence
        return None
    numeric = np.issubdtype(arr.dtype, np.integer) or np.issubdtype(arr.dtype, np.floating)
    return arr.astype(float) if arr.size and numeric else None
