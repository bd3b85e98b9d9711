"""Actors files: every participant's model parameters, and the population they came from.

An actors file is TOML, and it is data: :func:`read_actors` checks every key against
:class:`~papa_analysis.simulate.actors.ActorParams` and its parts (unknown keys, missing
keys, wrong types and out-of-range values are refused, each error naming the file, the
participant and the key), and never evaluates anything. Its layout::

    format = "papa-actors"
    version = 1
    source = "default-study"          # what the parameters were fitted to

    [participants."hhi01-p1"]         # one table per participant (humans and agents)
    kind = "human"
    height_m = 1.71
    ...                               # every ActorParams field; sex and age optional
    [participants."hhi01-p1".movement]
    v_max_mps = 2.81                  # every MovementParams field
    [participants."hhi01-p1".decision]
    [participants."hhi01-p1".noise]

    [population]                      # the humans' distribution, to draw new people
    n_participants = 20
    p_female = 0.6
    [population.mean]                 # mean of every parameter over the humans
    height_m = 1.69
    arm_to_height = 0.332             # body proportions, so arms scale with height
    [population.mean.movement]
    ...
    [population.sd]                   # and their SD (same keys)

:class:`FittedPopulation` draws new humans from ``[population]``: multiplicative
(positive) parameters log-normal with the file's mean and SD, signed ones normal.
"""

from __future__ import annotations

import json
import math
import re
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import asdict, dataclass, field, fields, replace
from pathlib import Path
from typing import Any

import numpy as np

from papa_analysis.errors import InputError
from papa_analysis.inputs import is_finite_number, is_integer, require_instance
from papa_analysis.io.files import write_atomically
from papa_analysis.model.params import DecisionParams, MovementParams
from papa_analysis.simulate.actors import (
    ActorParams,
    HumanPopulation,
    NoiseParams,
    _lognormal,
    papa_actor,  # noqa: F401 (the examples' template actor)
)

FORMAT = "papa-actors"
VERSION = 1
#: The nested parameter groups of an actor, and their classes.
PARTS: dict[str, type] = {
    "movement": MovementParams,
    "decision": DecisionParams,
    "noise": NoiseParams,
}
#: Top-level actor fields the population describes besides the nested groups.
_BODY = ("height_m", "arm_to_height", "waist_to_height")
_SCALARS = ("reaction_delay_s", "contact_pause_s", "grasp_pause_s")
#: Parameters that may be negative or zero (drawn normal, not log-normal).
_SIGNED = {"pickup_height_exponent", "pass_offset_x_m", "pass_offset_y_m", "c1", "c2"}


def _population_keys() -> dict[str, Any]:
    """The keys of ``[population.mean]`` (and ``.sd``): flat names, and each part's."""
    keys: dict[str, Any] = {k: None for k in (*_BODY, *_SCALARS)}
    keys["pass_offset_x_m"] = keys["pass_offset_y_m"] = None
    for part, cls in PARTS.items():
        keys[part] = {f.name: None for f in fields(cls)}
    return keys


@dataclass(frozen=True)
class FittedPopulation(HumanPopulation):
    """Simulated humans drawn from an actors file's population (mean and SD per parameter).

    A :class:`~papa_analysis.simulate.actors.HumanPopulation`, so it plugs into
    :class:`~papa_analysis.simulate.StudyConfig` unchanged; :meth:`draw` ignores the
    inherited distributions and PAPA's centre and draws every parameter from ``mean`` and
    ``sd`` instead: positive parameters log-normal with that mean and SD, signed ones
    (``_SIGNED``) normal; integer ones (``n_steps``) keep the mean. Arm length and waist
    height are drawn as proportions of the drawn height, so they scale with it as in people.

    Attributes
    ----------
    mean, sd : dict
        Nested as ``[population.mean]``: body (``height_m``, ``arm_to_height``,
        ``waist_to_height``), ``reaction_delay_s``, ``contact_pause_s``, ``grasp_pause_s``,
        ``pass_offset_x_m``, ``pass_offset_y_m`` and the tables ``movement``, ``decision``,
        ``noise``.
    n_participants : int
        Humans the distribution was taken over.
    p_female : float
        Share of women (inherited field).

    Examples
    --------
    >>> human = replace(papa_actor(), kind="human")
    >>> pop = population_of([human, replace(human, height_m=1.80)])
    >>> round(pop.mean["height_m"], 2)
    1.75
    >>> pop.draw(np.random.default_rng(0), papa_actor()).kind
    'human'
    """

    mean: Mapping[str, Any] = field(default_factory=dict)
    sd: Mapping[str, Any] = field(default_factory=dict)
    n_participants: int = 0

    def __post_init__(self) -> None:
        super().__post_init__()
        where = "FittedPopulation"
        if not (is_integer(self.n_participants) and self.n_participants >= 1):
            raise InputError(
                f"{where}: n_participants must be an integer >= 1, got {self.n_participants!r}"
            )
        for name, table in (("mean", self.mean), ("sd", self.sd)):
            _check_keys(table, _population_keys(), f"{where}: {name}")
            for key, value in _flat(table):
                if not is_finite_number(value):
                    raise InputError(
                        f"{where}: {name}.{key} must be a finite number, got {value!r}"
                    )
                if name == "sd" and value < 0:
                    raise InputError(f"{where}: sd.{key} must be >= 0, got {value!r}")
                if name == "mean" and key not in _SIGNED and value < 0:
                    raise InputError(f"{where}: mean.{key} must be >= 0, got {value!r}")

    def draw(
        self, rng: np.random.Generator, papa: ActorParams, *, sigma_s_shift: float = 0.0
    ) -> ActorParams:
        """Draw one new human from the fitted distribution (``papa`` is not used).

        ``sigma_s_shift`` is added to the drawn ``sigma_s`` (a condition effect), as
        :meth:`HumanPopulation.draw` does.
        """

        def one(key: str, mean: float, sd: float) -> float:
            if key in _SIGNED:
                return float(rng.normal(mean, sd))
            return mean * _lognormal(rng, sd / mean) if mean > 0 else 0.0

        female = bool(rng.random() < self.p_female)
        mean, sd = self.mean, self.sd
        flat_sd = dict(_flat(sd))
        value = {k: one(k, v, flat_sd[k]) for k, v in _flat(mean)}
        parts = {}
        for part, cls in PARTS.items():
            kwargs = {}
            for f in fields(cls):
                v = value[f"{part}.{f.name}"]
                kwargs[f.name] = round(mean[part][f.name]) if f.type == "int" else v
            parts[part] = cls(**kwargs)
        decision = parts["decision"]
        parts["decision"] = replace(decision, sigma_s=max(0.05, decision.sigma_s + sigma_s_shift))
        height = float(np.clip(value["height_m"], 1.40, 2.10))
        return ActorParams(
            kind="human",
            height_m=round(height, 4),
            arm_length_m=round(height * value["arm_to_height"], 4),
            waist_height_m=round(height * value["waist_to_height"], 4),
            **parts,
            **{k: value[k] for k in _SCALARS},
            pass_offset_m=(value["pass_offset_x_m"], value["pass_offset_y_m"]),
            sex="F" if female else "M",
            age=int(rng.integers(self.age_years[0], self.age_years[1] + 1)),
        )


def population_of(humans: Iterable[ActorParams]) -> FittedPopulation:
    """The distribution of ``humans``' parameters: mean and SD (n - 1) of each.

    Parameters
    ----------
    humans : iterable of ActorParams
        At least one; with one, every SD is 0.

    Returns
    -------
    FittedPopulation

    Examples
    --------
    >>> population_of([replace(papa_actor(), kind="human")]).sd["movement"]["k_v"]
    0.0
    """
    if isinstance(humans, (str, bytes, Mapping)) or not isinstance(humans, Iterable):
        raise InputError(
            f"population_of: expected one or more ActorParams, got {type(humans).__name__}"
        )
    people = list(humans)
    if not people or not all(isinstance(a, ActorParams) for a in people):
        raise InputError("population_of: expected one or more ActorParams")
    rows = [_population_row(a) for a in people]
    keys = [k for k, _ in _flat(rows[0])]
    stacked = {k: np.array([dict(_flat(r))[k] for r in rows], dtype=float) for k in keys}
    mean = {k: float(v.mean()) for k, v in stacked.items()}
    sd = {k: float(v.std(ddof=1)) if len(v) > 1 else 0.0 for k, v in stacked.items()}
    ages = [a.age for a in people if a.age is not None]
    sexes = [a.sex for a in people if a.sex is not None]
    return FittedPopulation(
        p_female=sum(s == "F" for s in sexes) / len(sexes) if sexes else 0.5,
        age_years=(min(ages), max(ages)) if ages else HumanPopulation().age_years,
        mean=_nest(mean),
        sd=_nest(sd),
        n_participants=len(people),
    )


def _population_row(actor: ActorParams) -> dict[str, Any]:
    row: dict[str, Any] = {
        "height_m": actor.height_m,
        "arm_to_height": actor.arm_length_m / actor.height_m,
        "waist_to_height": actor.waist_height_m / actor.height_m,
        **{k: getattr(actor, k) for k in _SCALARS},
        "pass_offset_x_m": actor.pass_offset_m[0],
        "pass_offset_y_m": actor.pass_offset_m[1],
    }
    for part in PARTS:
        row[part] = asdict(getattr(actor, part))
    return row


@dataclass(frozen=True)
class Actors:
    """The contents of an actors file.

    Attributes
    ----------
    participants : dict of str to ActorParams
        Every participant's parameters, by participant id (humans and agents).
    population : FittedPopulation
        The humans' distribution.
    source : str
        What the parameters were fitted to (a dataset name).

    Examples
    --------
    >>> actors = Actors.of({"p1": replace(papa_actor(), kind="human")}, source="example")
    >>> actors.population.n_participants
    1
    """

    participants: Mapping[str, ActorParams]
    population: FittedPopulation
    source: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.participants, Mapping) or not self.participants:
            raise InputError("Actors: participants must be a non-empty mapping id -> ActorParams")
        for pid, actor in self.participants.items():
            if not isinstance(pid, str) or not pid:
                raise InputError(f"Actors: participant ids must be non-empty strings, got {pid!r}")
            require_instance(actor, f"Actors: participant {pid!r}", ActorParams, "an ActorParams")
        require_instance(
            self.population, "Actors: population", FittedPopulation, "a FittedPopulation"
        )
        if not isinstance(self.source, str):
            raise InputError(f"Actors: source must be a string, got {self.source!r}")

    @classmethod
    def of(cls, participants: Mapping[str, ActorParams], *, source: str = "") -> Actors:
        """Actors with the population taken over the humans among ``participants``.

        Raises
        ------
        InputError
            If there is no human (a population needs at least one).
        """
        if not isinstance(participants, Mapping):
            raise InputError(
                f"Actors.of: participants must be a mapping id -> ActorParams, "
                f"got {type(participants).__name__}"
            )
        humans = [
            a for a in participants.values() if isinstance(a, ActorParams) and a.kind == "human"
        ]
        if not humans:
            raise InputError("Actors.of: no human among the participants to take a population over")
        return cls(dict(participants), population_of(humans), source)

    def study_config(self, config: Any = None) -> Any:
        """A study configuration whose humans are drawn from this file's population.

        New people, not twins: for power analyses and other designs than the calibrated
        study's (:func:`~papa_analysis.simulate.simulate_twins` replays the study's own
        people). PAPA, the protocol, the geometry and the per-condition ``sigma_s`` shift
        stay those of ``config``: the population is taken over every calibrated human, and
        the shift keeps the HAI-informed condition's effect on top of it.

        Parameters
        ----------
        config : StudyConfig, optional
            The configuration to start from (default :class:`StudyConfig`).

        Returns
        -------
        StudyConfig

        Examples
        --------
        >>> actors = Actors.of({"p1": replace(papa_actor(), kind="human")})
        >>> type(actors.study_config().population).__name__
        'FittedPopulation'
        """
        from papa_analysis.simulate.study import StudyConfig

        base = StudyConfig() if config is None else config
        require_instance(base, "Actors.study_config: config", StudyConfig, "a StudyConfig")
        return replace(base, population=self.population)

    @classmethod
    def from_simulated(cls, dataset: Any) -> Actors:
        """The true actors of a simulated dataset, from its provenance.

        Parameters
        ----------
        dataset : papa_analysis.io.Dataset
            Simulated by :mod:`papa_analysis.simulate` (``meta.provenance["actors"]``).

        Returns
        -------
        Actors
            Every participant's parameters as simulated: the ideal calibration, against
            which a fitted one can be compared.

        Raises
        ------
        InputError
            If the dataset's provenance holds no actors.
        """
        from papa_analysis.inputs import require_dataset

        require_dataset(dataset, "Actors.from_simulated: dataset")
        recorded = dataset.meta.provenance.get("actors") if dataset.meta.simulated else None
        if not isinstance(recorded, Mapping) or not recorded:
            raise InputError(
                f"Actors.from_simulated: dataset {dataset.meta.name!r} records no simulated "
                "actors in its provenance (recorded data, or not made by papa_analysis.simulate)"
            )
        where = f"dataset {dataset.meta.name!r} provenance"
        people = {
            str(pid): actor_from_dict(d, f"{where}, participant {pid!r}")
            for pid, d in recorded.items()
        }
        return cls.of(people, source=dataset.meta.name)


def _require_keys(
    got: Iterable[str],
    expected: Iterable[str],
    where: str,
    *,
    optional: Iterable[str] = (),
    kind: str = "key",
    expected_text: str | None = None,
) -> None:
    """Refuse unknown keys and missing ones (but ``optional``), naming both at once."""
    got, expected = set(got), set(expected)
    unknown = sorted(got - expected)
    missing = sorted(expected - got - set(optional))
    if unknown or missing:
        found = ([f"unknown {kind}(s) {unknown}"] if unknown else []) + (
            [f"missing {kind}(s) {missing}"] if missing else []
        )
        tail = f"expected the keys {sorted(expected)}" if expected_text is None else expected_text
        raise InputError(f"{where}: " + "; ".join(found) + f"; {tail}")


def actor_from_dict(data: Any, where: str) -> ActorParams:
    """An :class:`ActorParams` from its dictionary (``ActorParams.to_dict`` or an actors
    file's participant table), every key checked.

    Parameters
    ----------
    data : mapping
        Every field of ActorParams (``sex`` and ``age`` optional), ``movement``,
        ``decision`` and ``noise`` as tables of every field of their class.
    where : str
        How errors name the source (``"actors.toml, participant 'p1'"``).

    Returns
    -------
    ActorParams

    Raises
    ------
    InputError
        Naming ``where`` and the key: unknown or missing keys, a value of the wrong type,
        a value out of range.

    Examples
    --------
    >>> actor_from_dict(replace(papa_actor(), kind="human").to_dict(), "example").kind
    'human'
    """
    if not isinstance(data, Mapping):
        raise InputError(f"{where}: expected a table of parameters, got {type(data).__name__}")
    optional = {"sex", "age"}
    expected = {f.name: PARTS.get(f.name) for f in fields(ActorParams)}
    _require_keys(data, expected, where, optional=optional)
    kwargs: dict[str, Any] = {}
    for name, cls in expected.items():
        if name not in data or (name in optional and data[name] is None):
            continue
        value = data[name]
        if cls is not None:
            kwargs[name] = _part(value, cls, f"{where}, [{name}]")
        elif name in ("kind", "sex"):
            if not isinstance(value, str):
                raise InputError(f"{where}: {name} must be a string, got {value!r}")
            kwargs[name] = value
        elif name == "age":
            if not is_integer(value):
                raise InputError(f"{where}: age must be an integer, got {value!r}")
            kwargs[name] = int(value)
        elif name == "pass_offset_m":
            if not (
                isinstance(value, list | tuple) and len(value) == 2 and all(map(_number, value))
            ):
                raise InputError(
                    f"{where}: pass_offset_m must be two numbers [dx, dy], got {value!r}"
                )
            kwargs[name] = (float(value[0]), float(value[1]))
        else:
            if not _number(value):
                raise InputError(f"{where}: {name} must be a number, got {value!r}")
            kwargs[name] = float(value)
    try:
        return ActorParams(**kwargs)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def _number(value: Any) -> bool:
    return is_finite_number(value)


def _part(value: Any, cls: type, where: str) -> Any:
    if not isinstance(value, Mapping):
        raise InputError(f"{where}: expected a table of {cls.__name__} fields, got {value!r}")
    names = {f.name: f.type for f in fields(cls)}
    expected_text = f"expected the {cls.__name__} keys {sorted(names)}"
    _require_keys(value, names, where, expected_text=expected_text)
    kwargs = {}
    for name, kind in names.items():
        v = value[name]
        if kind == "int":
            if not is_integer(v):
                raise InputError(f"{where}: {name} must be an integer, got {v!r}")
        elif not _number(v):
            raise InputError(f"{where}: {name} must be a number, got {v!r}")
        kwargs[name] = int(v) if kind == "int" else float(v)
    try:
        return cls(**kwargs)
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


def _check_keys(table: Any, expected: Mapping[str, Any], where: str) -> None:
    if not isinstance(table, Mapping):
        raise InputError(f"{where}: expected a table, got {type(table).__name__}")
    _require_keys(table, expected, where)
    for key, sub in expected.items():
        if sub is not None:
            _check_keys(table[key], sub, f"{where}.{key}")


def _flat(table: Mapping[str, Any], prefix: str = "") -> list[tuple[str, Any]]:
    out = []
    for key, value in table.items():
        if isinstance(value, Mapping):
            out += _flat(value, f"{prefix}{key}.")
        else:
            out.append((f"{prefix}{key}", value))
    return out


def _nest(flat: Mapping[str, Any]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in flat.items():
        *parents, last = key.split(".")
        node = out
        for p in parents:
            node = node.setdefault(p, {})
        node[last] = value
    return out


def read_actors(path: str | Path) -> Actors:
    """Read and check an actors file.

    Parameters
    ----------
    path : str or Path
        The TOML file (see the module's documentation for its layout).

    Returns
    -------
    Actors

    Raises
    ------
    InputError
        If the file is missing or not TOML, or any key is unknown, missing, of the wrong
        type or out of range; the message names the file, the participant and the key.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "actors.toml"
    >>> _ = write_actors(Actors.of({"p1": replace(papa_actor(), kind="human")}), path)
    >>> list(read_actors(path).participants)
    ['p1']
    """
    if not isinstance(path, str | Path):
        raise InputError(f"read_actors: path must be a str or Path, got {type(path).__name__}")
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the actors file: {exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not a valid TOML file: {exc}") from None
    top = {
        "format": None,
        "version": None,
        "source": None,
        "participants": None,
        "population": None,
    }
    _require_keys(
        data,
        top,
        str(path),
        kind="top-level key",
        expected_text=f"an actors file has {sorted(top)}",
    )
    if data["format"] != FORMAT or data["version"] != VERSION:
        raise InputError(
            f"{path}: format/version must be {FORMAT!r}/{VERSION}, got "
            f"{data['format']!r}/{data['version']!r} (not an actors file of this version)"
        )
    if not isinstance(data["source"], str):
        raise InputError(f"{path}: source must be a string, got {data['source']!r}")
    people = data["participants"]
    if not isinstance(people, Mapping) or not people:
        raise InputError(f"{path}: [participants] must hold at least one participant table")
    participants = {
        pid: actor_from_dict(table, f"{path}, participant {pid!r}") for pid, table in people.items()
    }
    population = _population_from(data["population"], f"{path}, [population]")
    return Actors(participants, population, data["source"])


def _population_from(table: Any, where: str) -> FittedPopulation:
    expected = {
        "n_participants": None,
        "p_female": None,
        "age_years": None,
        "mean": None,
        "sd": None,
    }
    _check_keys(table, expected, where)
    ages = table["age_years"]
    if not (isinstance(ages, list) and len(ages) == 2 and all(is_integer(a) for a in ages)):
        raise InputError(f"{where}: age_years must be two integers [low, high], got {ages!r}")
    try:
        return FittedPopulation(
            p_female=table["p_female"],
            age_years=(int(ages[0]), int(ages[1])),
            mean=table["mean"],
            sd=table["sd"],
            n_participants=table["n_participants"],
        )
    except InputError as exc:
        raise InputError(f"{where}: {exc}") from None


_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(name: str) -> str:
    return name if _BARE_KEY.match(name) else json.dumps(name)


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if is_integer(value):
        return str(int(value))
    if isinstance(value, float):
        if not math.isfinite(value):
            raise InputError(f"write_actors: cannot write the non-finite number {value!r}")
        return repr(float(value))  # a NumPy float prints as np.float64(...)
    if isinstance(value, str):
        return json.dumps(value)  # JSON string escapes are valid TOML basic-string escapes
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    raise InputError(f"write_actors: cannot write {value!r} ({type(value).__name__})")


def _table(lines: list[str], header: str, table: Mapping[str, Any]) -> None:
    """Append ``[header]`` with the table's plain keys, then its sub-tables."""
    lines += ["", f"[{header}]"]
    subs = []
    for key, value in table.items():
        if isinstance(value, Mapping):
            subs.append((key, value))
        elif value is not None:
            lines.append(f"{_key(key)} = {_value(value)}")
    for key, value in subs:
        _table(lines, f"{header}.{_key(key)}", value)


def actors_toml(actors: Actors) -> str:
    """The text of the actors file of ``actors`` (what :func:`write_actors` writes).

    Examples
    --------
    >>> print(actors_toml(Actors.of({"p1": replace(papa_actor(), kind="human")})).splitlines()[0])
    # papa-analysis actors file: model parameters of every participant (data, not code).
    """
    require_instance(actors, "actors_toml: actors", Actors, "an Actors")
    lines = [
        "# papa-analysis actors file: model parameters of every participant (data, not code).",
        "# Read by papa simulate --actors, papa check-model and papa power; see "
        "docs/fitting.md (Calibration).",
        f"format = {_value(FORMAT)}",
        f"version = {VERSION}",
        f"source = {_value(actors.source)}",
    ]
    for pid, actor in actors.participants.items():
        _table(lines, f"participants.{_key(pid)}", actor.to_dict())
    pop = actors.population
    _table(
        lines,
        "population",
        {
            "n_participants": pop.n_participants,
            "p_female": float(pop.p_female),
            "age_years": list(pop.age_years),
            "mean": pop.mean,
            "sd": pop.sd,
        },
    )
    return "\n".join(lines) + "\n"


def write_actors(actors: Actors, path: str | Path) -> Path:
    """Write ``actors`` as an actors file, whole or not at all.

    Parameters
    ----------
    actors : Actors
        What to write.
    path : str or Path
        The file; its folder must exist.

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    InputError
        If ``actors`` is not an :class:`Actors` or the file cannot be written.

    Examples
    --------
    >>> import tempfile
    >>> path = write_actors(Actors.of({"p1": replace(papa_actor(), kind="human")}),
    ...                     Path(tempfile.mkdtemp()) / "actors.toml")
    >>> path.name
    'actors.toml'
    """
    text = actors_toml(actors)
    if not isinstance(path, str | Path):
        raise InputError(f"write_actors: path must be a str or Path, got {type(path).__name__}")
    return write_atomically(path, lambda p: p.write_text(text, encoding="utf-8"))
