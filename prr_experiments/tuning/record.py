"""The ``tuned.json`` record of ``prr-tune``: each controller's best gains, as the reports read
them.

A ``tuned.json`` is a JSON object with one :class:`TunedResult` per tuned controller, keyed by
the controller's name. :func:`write_tuned` adds (or replaces) one controller's entry,
:func:`read_tuned` reads them all and refuses a file that is not such a record, naming the
controller, the field and what is allowed. Standard library only (no Optuna): ``prr-report``
reads the record without importing the tuner.
"""

from __future__ import annotations

import dataclasses
import json
import math
import types
import typing
from dataclasses import dataclass
from pathlib import Path

from prr_experiments.io import write_json

#: The record's file name in a report folder.
TUNED_FILE = "tuned.json"
#: How :func:`prr_experiments.io.write_json` writes an infinite float (an unlimited torque).
_INFINITIES = {"inf": math.inf, "-inf": -math.inf}


class TunedFileError(ValueError):
    """A ``tuned.json`` cannot be read as ``prr-tune`` results (the message says why)."""


@dataclass(frozen=True)
class TunedResult:
    """One controller's best trial of a ``prr-tune`` study.

    Parameters
    ----------
    study : str
        The Optuna study's name.
    trials : int
        Trials in the study when it was recorded.
    objective : str
        What was minimized: the metric (one condition), or ``mean normalized <metric>``.
    value : float
        The best trial's objective (the metric's unit, or dimensionless when normalized).
    torque_limit_Nm : float
        The peak motor torque allowed on every condition and replicate (N*m; inf: none).
    overrides : list of str
        The conditions in words: the overrides of the one condition, or one line naming the
        conditions.
    gains : dict of str to float
        The best gains (SI units), in the search space's order.
    metrics : dict
        ``x_err_max_mm``, ``y_err_max_mm`` (mm), ``phi_err_max_deg`` (deg): the largest
        magnitude (with its sign) over every condition and replicate; ``torque_max_Nm``: the
        peak torque over all of them (N*m).
    conditions : list of list of str or None
        The training conditions' overrides (None in records of a single condition made before
        the two modes were one).
    reference : list of str or None
        The reference controller's overrides that normalize each condition (None: the raw
        metric is minimized).
    normalization : str or None
        The normalization in words (None without a reference).
    normalized_errors : list of float or None
        Per condition, the mean over replicates of ``|error| / |reference error|``.
    sampler_seed : int or None
        The study's ``--seed``.
    edges : dict of str to str or None
        The gains at an edge of their search range: gain -> ``"low"`` or ``"high"``.
    """

    study: str
    trials: int
    objective: str
    value: float
    torque_limit_Nm: float
    overrides: list[str]
    gains: dict[str, float]
    metrics: dict
    conditions: list[list[str]] | None = None
    reference: list[str] | None = None
    normalization: str | None = None
    normalized_errors: list[float] | None = None
    sampler_seed: int | None = None
    edges: dict[str, str] | None = None

    def to_json(self) -> dict:
        """The entry as written in ``tuned.json`` (fields that are None are left out)."""
        return {key: value for key, value in dataclasses.asdict(self).items() if value is not None}

    @classmethod
    def from_json(cls, entry: object, where: str) -> TunedResult:
        """The record of one ``tuned.json`` entry.

        Parameters
        ----------
        entry : object
            The entry as parsed from JSON.
        where : str
            How messages name the entry (the file and the controller).

        Raises
        ------
        TunedFileError
            If the entry is not an object, lacks a field, has an unknown one or a field of the
            wrong type.
        """
        if not isinstance(entry, dict):
            raise TunedFileError(f"{where} is not a JSON object (it holds a {_kind(entry)})")
        hints = typing.get_type_hints(cls)
        fields = {field.name: field for field in dataclasses.fields(cls)}
        unknown = sorted(set(entry) - set(fields))
        if unknown:
            raise TunedFileError(f"{where}: {unknown} are not fields; allowed: {list(fields)}")
        required = [n for n, field in fields.items() if field.default is dataclasses.MISSING]
        missing = [name for name in required if name not in entry]
        if missing:
            raise TunedFileError(f"{where} lacks {missing}; a prr-tune record has {required}")
        values = {name: _checked(name, entry[name], hints[name], where) for name in entry}
        for gain, value in values["gains"].items():
            _checked(f"gains.{gain}", value, float, where)
        return cls(**values)


#: JSON's names of the Python types a JSON document parses to.
_JSON_KINDS = {
    bool: "boolean",
    int: "number",
    float: "number",
    str: "string",
    list: "list",
    dict: "object",
    type(None): "null",
}


def _kind(value: object) -> str:
    return _JSON_KINDS.get(type(value), type(value).__name__)


def _checked(name: str, value: object, hint: object, where: str) -> object:
    """``value`` of field ``name`` if its JSON type fits ``hint`` (a number for a float, "inf"
    written for an infinite one), else :class:`TunedFileError`."""
    allowed = typing.get_args(hint) if isinstance(hint, types.UnionType) else (hint,)
    kinds = tuple(typing.get_origin(kind) or kind for kind in allowed)
    if float in kinds:
        value = _INFINITIES.get(value, value) if isinstance(value, str) else value
        kinds += (int,)
    if isinstance(value, kinds) and not isinstance(value, bool):
        return float(value) if float in kinds and isinstance(value, int) else value
    words = " or ".join(dict.fromkeys(_JSON_KINDS[kind] for kind in kinds))
    raise TunedFileError(
        f"{where}: {name} = {value!r} is not allowed (a {_kind(value)}); allowed: {words}"
    )


def read_tuned(path: Path) -> dict[str, TunedResult] | None:
    """The ``prr-tune`` results recorded in ``path``, by controller; None if there is no file.

    Raises
    ------
    TunedFileError
        If the file cannot be read as JSON, is not an object or holds an entry that is not a
        :class:`TunedResult`.
    """
    path = Path(path)
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as error:
        problem = " ".join(str(error).split())
        raise TunedFileError(f"{path} cannot be read as JSON: {problem}") from error
    if not isinstance(data, dict):
        held = "is empty" if data is None else f"holds a {_kind(data)}"
        raise TunedFileError(f"{path} is not a JSON object (it {held})")
    return {
        controller: TunedResult.from_json(entry, f"{path}: controller {controller!r}")
        for controller, entry in data.items()
    }


def write_tuned(path: Path, controller: str, result: TunedResult) -> Path:
    """Add (or replace) ``controller``'s entry of the ``tuned.json`` at ``path``; returns it.

    Raises
    ------
    TunedFileError
        If ``path`` exists and is not a ``tuned.json`` (it is left as it is).
    """
    records = read_tuned(path) or {}
    records[controller] = result
    return write_json(Path(path), {name: entry.to_json() for name, entry in records.items()})
