"""A sweep's job configs: Hydra's composition once per distinct set of config-group overrides,
each job's value overrides applied to a copy of it.

Hydra 1.3 composes one job (``ConfigLoaderImpl._load_configuration_impl``) in two parts:

1. the *group composition*: the defaults list built from the config-group overrides
   (``create_defaults_list``) and the merge of every config it names
   (``_compose_config_from_defaults_list``). Nothing else enters it: which overrides are group
   overrides is Hydra's own classification (``Overrides``: the key is a config group and the
   value not a dict), and the value overrides are only carried through to part 2;
2. the *job's part*: its value overrides applied to that config
   (``_apply_overrides_to_config``), then ``hydra.overrides``, ``hydra.runtime`` and
   ``hydra.job`` filled in.

:class:`PrecomposedConfigLoader` runs part 1 (:mod:`._groups`) once per distinct tuple of group
overrides and keeps the result pickled (a copy is one unpickling, a few times faster than
``copy.deepcopy`` and equal to it), and part 2 for every job. Part 2 is Hydra's code, repeated
in :func:`_finish_job_config` because Hydra has it inline: ``hydra-core`` is bounded to 1.3 in
``pyproject.toml`` and ``tests/hydra_plugins/test_composition.py`` checks every job of every
shipped experiment, and random grids, against Hydra's own ``load_sweep_config``. A sweep with
``hydra.searchpath`` (it changes where configs are found) is composed by Hydra itself.
"""

# No `from __future__ import annotations`: Hydra's plugin scan imports this module before it
# is in sys.modules, where dataclasses cannot resolve string annotations.
import os
import re
import sys
from dataclasses import dataclass, field, replace
from typing import Any

from hydra import __version__ as hydra_version
from hydra import version
from hydra._internal.config_loader_impl import ConfigLoaderImpl, get_overrides_dirname
from hydra._internal.defaults_list import Overrides
from hydra.core.config_loader import ConfigLoader
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override, OverrideType, ValueType
from hydra.core.utils import JobRuntime
from hydra.errors import ConfigCompositionException
from hydra.types import RunMode
from omegaconf import Container, DictConfig, ListConfig, OmegaConf, open_dict
from omegaconf.errors import OmegaConfBaseException

from hydra_plugins.prr_sweeper._groups import (
    GroupComposer,
    GroupComposition,
    GroupKey,
    thawed,
)


@dataclass
class _Cache:
    compositions: dict = field(default_factory=dict)  # GroupKey -> GroupComposition
    errors: dict = field(default_factory=dict)  # GroupKey -> the composition's exception
    parsed: dict = field(default_factory=dict)  # override as typed -> Hydra's Override
    numbers: dict = field(default_factory=dict)  # a number override's form -> a parse of one
    groups: dict = field(default_factory=dict)  # key or group -> whether it is a config group


class _Groups:
    """What Hydra's ``Overrides`` asks a repository (whether a key is a config group),
    answered once per key: the sweep's configs do not change while it runs."""

    def __init__(self, repository, known: dict) -> None:
        self._repository = repository
        self._known = known

    def group_exists(self, config_path: str) -> bool:
        if config_path not in self._known:
            self._known[config_path] = self._repository.group_exists(config_path)
        return self._known[config_path]


class PrecomposedConfigLoader(ConfigLoader):
    """Hydra's config loader, with ``load_sweep_config`` served from group compositions.

    Every other method is the wrapped loader's. Pickled (a launcher sends it to its workers),
    it keeps its group compositions but not their errors: a worker meets a failing group
    composition by composing it again, with Hydra's own exception.

    Parameters
    ----------
    loader : ConfigLoader
        Hydra's loader (a ``ConfigLoaderImpl``; any other is used as it is, uncached).
    """

    def __init__(self, loader: ConfigLoader) -> None:
        self.loader = loader
        self._cache = _Cache()
        self._parser = None
        self._composer = None
        self._merged: dict = {}  # a pickled loader's kept merges, for its composer

    def __getstate__(self) -> dict:
        merged = self.kept_merges() or self._merged
        return {"loader": self.loader, "compositions": self._cache.compositions, "merged": merged}

    def __setstate__(self, state: dict) -> None:
        self.__init__(state["loader"])
        self._cache.compositions = dict(state["compositions"])
        self._merged = dict(state.get("merged", {}))

    # -- the cache -----------------------------------------------------------------------------

    @property
    def caches(self) -> bool:
        """Whether this loader composes from its cache (Hydra's own loader underneath)."""
        return isinstance(self.loader, ConfigLoaderImpl)

    def _parse(self, overrides: list[str]) -> list[Override]:
        """Hydra's parse of each override, once per distinct string (a pure function of it;
        the Override objects are only read); a plain number set on a key whose plain numbers
        of that form Hydra has parsed already, from that parse (:func:`_number_form`)."""
        if self._parser is None:
            self._parser = OverridesParser.create()
        for line in overrides:
            if line in self._cache.parsed:
                continue
            form = _number_form(line)
            template = self._cache.numbers.get(form[0]) if form is not None else None
            if template is not None:
                self._cache.parsed[line] = replace(template, _value=form[1], input_line=line)
                continue
            # One line at a time, in order: the first that does not parse raises, as Hydra's
            # parse of the whole list does.
            (override,) = self._parser.parse_overrides(overrides=[line])
            self._cache.parsed[line] = override
            if form is not None and _is_number_setting(override, form):
                self._cache.numbers[form[0]] = override
        return [self._cache.parsed[line] for line in overrides]

    def group_key(self, master_config: DictConfig, sweep_overrides: list[str]) -> GroupKey | None:
        """The group overrides of one job, or None where the job is composed uncached (no
        ``ConfigLoaderImpl``, or a ``hydra.searchpath`` override).

        Raises
        ------
        hydra.errors.HydraException
            If an override does not parse, or is a sweep (Hydra's errors, as it raises them).
        """
        if not self.caches:
            return None
        parsed = self._parse(_job_overrides(master_config, sweep_overrides))
        return self._split(master_config, parsed)[0]

    def _split(
        self, master_config: DictConfig, parsed: list[Override]
    ) -> tuple[GroupKey | None, list[Override]]:
        """The group key of a job's parsed overrides and its value overrides (Hydra's checks
        and classification, in Hydra's order)."""
        ConfigLoaderImpl.validate_sweep_overrides_legal(parsed, RunMode.RUN, from_shell=True)
        searched = any(override.get_key_element() == "hydra.searchpath" for override in parsed)
        if searched or master_config.hydra.searchpath:
            return None, []  # it changes where configs are found: Hydra's own composition
        config_name = master_config.hydra.job.config_name
        groups = _Groups(self.loader.repository, self._cache.groups)
        values = Overrides(groups, parsed).config_overrides
        value_ids = {id(override) for override in values}
        group_lines = tuple(o.input_line for o in parsed if id(o) not in value_ids)
        return (config_name, group_lines), values

    def compose_groups(self, key: GroupKey) -> GroupComposition:
        """Part 1 of the composition for ``key`` (from the cache after the first time).

        Raises
        ------
        hydra.errors.HydraException, omegaconf.errors.OmegaConfBaseException
            Hydra's composition error, the same every time for the same key.
        """
        if key in self._cache.compositions:
            return self._cache.compositions[key]
        if key in self._cache.errors:
            raise self._cache.errors[key].with_traceback(None)
        try:
            composition = self._groups().compose(key)
        except (OmegaConfBaseException, ConfigCompositionException) as error:
            self._cache.errors[key] = error
            raise
        self._cache.compositions[key] = composition
        return composition

    def compose_sweep(self, keys) -> dict:
        """:meth:`compose_groups` of every one of ``keys``, their common beginnings merged
        once (:class:`~._groups.GroupComposer`); returns each failing key's error."""
        keys = [key for key in dict.fromkeys(keys) if key not in self._cache.compositions]
        errors = self._groups().plan(k for k in keys if k not in self._cache.errors)
        self._cache.errors.update(errors)
        for key in keys:
            try:
                self.compose_groups(key)
            except (OmegaConfBaseException, ConfigCompositionException) as error:
                errors[key] = error
        return errors

    def kept_merges(self) -> dict:
        """The merges its composer kept (prefix -> pickled config), for another loader."""
        return {} if self._composer is None else self._composer.kept_merges()

    def keep_merges(self, merged: dict) -> None:
        """Continue from ``merged`` (another loader's :meth:`kept_merges`) too."""
        if self._composer is None:
            self._merged.update(merged)
        else:
            self._composer.keep_merges(merged)

    def check_sweep(self, keys, compose_elsewhere=None) -> dict:
        """What a sweep composes before its first job: the group compositions of the fewest of
        ``keys`` (in a greedy count) that together name every group override and primary
        config of them (:func:`covering`, the first job's key first), or of every key where one
        of those fails (then every failing key is known before the first job). Returns each
        failing key's error. A key left out is composed where its first job runs (the worker,
        the array task, this process for the basic launcher); its error, which only a
        combination of options that each compose could have, is that job's ``invalid_config``.

        ``compose_elsewhere(loader, keys)``, where given (the joblib launcher's
        :meth:`~._launchers.PrrJoblibLauncher.compose_groups`), starts composing ``keys`` in
        other processes and returns what waits for them (key -> its ``GroupComposition``, None
        where it failed); it gets two thirds of the covering keys, this process composes the
        rest meanwhile (the first job's key first), and a failure there has every key composed
        here.

        Composing every combination up front took a 384-combination study 21 s before its
        first job, one core working (about 50 ms a composition); every option is still
        composed before the first job, and a typo in one still refuses its jobs at once.
        """
        keys = list(dict.fromkeys(keys))
        cover = [key for key in covering(keys) if key not in self._cache.compositions]
        # A third here (the first job's key first), the rest elsewhere while this composes.
        here = cover if compose_elsewhere is None or len(cover) < 3 else cover[: len(cover) // 3]
        elsewhere = cover[len(here) :]
        waiting = compose_elsewhere(self, elsewhere) if elsewhere else dict
        errors = self.compose_sweep(here)
        composed = waiting()
        for key in elsewhere:
            if composed.get(key) is None:
                errors[key] = None  # failed there (or not composed): composed here below
            else:
                self._cache.compositions[key] = composed[key]
        if errors:
            errors = self.compose_sweep(keys)
        return errors

    def _groups(self) -> GroupComposer:
        if self._composer is None:
            self._composer = GroupComposer(self.loader, self._merged)
        return self._composer

    def only(self, keys) -> "PrecomposedConfigLoader":
        """A loader over the same Hydra loader holding the compositions of ``keys`` only (what
        one worker needs: a study of 192 group combinations need not travel with every job)."""
        subset = PrecomposedConfigLoader(self.loader)
        subset._cache.compositions = {
            key: self._cache.compositions[key] for key in keys if key in self._cache.compositions
        }
        return subset

    # -- ConfigLoader ---------------------------------------------------------------------------

    def load_sweep_config(
        self, master_config: DictConfig, sweep_overrides: list[str]
    ) -> DictConfig:
        """One job's config, equal to Hydra's ``load_sweep_config``."""
        return self.load_job_configs(master_config, sweep_overrides)[0]

    def load_job_configs(
        self, master_config: DictConfig, sweep_overrides: list[str]
    ) -> tuple[DictConfig, DictConfig | None]:
        """One job's config (:meth:`load_sweep_config`) and its task config: what Hydra's
        ``run_job`` makes of it (``copy.deepcopy`` of it without ``hydra``), here from the
        group composition's task part and the job's own value overrides; None where that
        could differ (:func:`_commutes`) and the job's config is to be copied instead."""
        if not self.caches:
            return self.loader.load_sweep_config(master_config, list(sweep_overrides)), None
        config_name = master_config.hydra.job.config_name
        parsed = self._parse(_job_overrides(master_config, sweep_overrides))
        key, values = self._split(master_config, parsed)
        if key is None:
            return self.loader.load_sweep_config(master_config, list(sweep_overrides)), None
        composition = self.compose_groups(key)
        config = thawed(composition.config_with_runtime)
        separable = _commutes(config, values)  # else Hydra's order, from the plain copy
        if not separable:
            config = thawed(composition.config)
        try:
            _finish_job_config(config, parsed, values, composition, config_name, separable)
            task = None
            if separable:
                task = thawed(composition.task)
                ConfigLoaderImpl._apply_overrides_to_config(
                    [value for value in values if not value.is_hydra_override()], task
                )
        except OmegaConfBaseException as error:
            raise ConfigCompositionException().with_traceback(sys.exc_info()[2]) from error
        for composed in (config, task) if task is not None else (config,):
            OmegaConf.copy_cache(from_config=master_config, to_config=composed)
        return config, task

    def load_configuration(self, *args: Any, **options: Any) -> DictConfig:
        return self.loader.load_configuration(*args, **options)

    def get_search_path(self):
        return self.loader.get_search_path()

    def get_sources(self):
        return self.loader.get_sources()

    def list_groups(self, parent_name: str):
        return self.loader.list_groups(parent_name)

    def get_group_options(self, *args: Any, **options: Any):
        return self.loader.get_group_options(*args, **options)

    def compute_defaults_list(self, *args: Any, **options: Any):
        return self.loader.compute_defaults_list(*args, **options)


def covering(keys: list[GroupKey]) -> list[GroupKey]:
    """Some of ``keys`` that together name every primary config and group override line the
    others name: the first key, then each time the key naming most of what is still unnamed
    (the first such in order), until nothing is; in ``keys``' order. A grid of ``m`` options
    of one group by ``n`` of another gives ``max(m, n)`` keys."""
    if not keys:
        return []

    names = [{("config", config)} | {("line", line) for line in lines} for config, lines in keys]
    unnamed = set().union(*names) - names[0]
    chosen = {0}
    while unnamed:
        best = max(range(len(keys)), key=lambda index: len(names[index] & unnamed))
        chosen.add(best)
        unnamed -= names[best]
    return [keys[index] for index in sorted(chosen)]


#: ``key=number``: a dotted key of plain names and a number Hydra's grammar reads as one INT or
#: FLOAT token (a sign, an integer part without leading zeros, a fraction; no exponent or ``_``).
_NUMBER_SETTING = re.compile(
    r"(?P<key>[A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z_][A-Za-z0-9_]*)*)="
    r"(?P<value>(?P<sign>-?)(?:0|[1-9][0-9]*)(?P<fraction>\.[0-9]+)?)"
)


def _number_form(line: str) -> tuple[tuple, int | float] | None:
    """``((key, sign, whether a fraction), value)`` of a ``key=number`` override line (the
    number as Hydra's visitor makes it: ``int`` or ``float`` of its text), else None. Hydra
    parses two lines of one form alike: the same tokens, the number's text aside."""
    match = _NUMBER_SETTING.fullmatch(line)
    if match is None:
        return None
    fraction = match["fraction"] is not None
    value = float(match["value"]) if fraction else int(match["value"])
    return (match["key"], match["sign"], fraction), value


def _is_number_setting(override: Override, form: tuple) -> bool:
    """Whether Hydra's ``override`` of a line of ``form`` sets its key to its number."""
    (key, _, _), value = form
    return (
        override.type == OverrideType.CHANGE
        and override.value_type == ValueType.ELEMENT
        and override.package is None
        and override.key_or_group == key
        and type(override._value) is type(value)
        and override._value == value
    )


def _job_overrides(master_config: DictConfig, sweep_overrides: list[str]) -> list[str]:
    """What ``load_sweep_config`` composes: the sweep's Hydra overrides, then the job's."""
    return list(OmegaConf.to_container(master_config.hydra.overrides.hydra)) + list(sweep_overrides)


def _commutes(config: DictConfig, values: list[Override]) -> bool:
    """Whether each value override touches its own key's nodes only: then applying ``values``
    after :func:`._groups.set_runtime_sources` gives what Hydra's order (the value overrides
    first) gives, and the task config is the task part's with the non-Hydra ones applied. No
    override writes under ``hydra.runtime`` or onto ``hydra`` itself, and none reads anything
    else, which only resolving an interpolation could: a key along one (``OmegaConf.update``
    resolves each node on its way), ``+``/``~`` onto one (``select`` resolves it), a list or
    dict merged onto one or into nodes that may hold one, a value that is one. Setting a
    plain value onto an interpolation (``hydra.sweep.dir=...``) replaces it unread."""
    for override in values:
        key, value = override.key_or_group, override.value()
        if key == "hydra" or key.startswith("hydra.runtime") or "[" in key:
            return False
        if isinstance(value, dict) or "${" in str(value):
            return False
        reads_target = override.is_add() or override.is_delete() or isinstance(value, list)
        if _through_interpolation(config, key.split("."), reads_target):
            return False
    return True


def _through_interpolation(node: Container, path: list[str], reads_target: bool) -> bool:
    """Whether an interpolation lies along ``path`` before its end (or at its end, where
    ``reads_target``)."""
    for depth, part in enumerate(path, start=1):
        if isinstance(node, ListConfig):
            if not part.isdigit():
                return True  # not a list index: let Hydra's order decide
            if int(part) >= len(node):
                return False
            child = node._get_node(int(part), validate_access=False)
        else:
            child = node._get_node(part, validate_access=False)
        if child is None:
            return False  # a new key: nothing further to resolve
        if child._is_interpolation():
            return depth < len(path) or reads_target
        if isinstance(child, Container) and (child._is_missing() or child._is_none()):
            # A group deleted or left unset (~controller): nothing to walk into, and Hydra's
            # own order is what gives its error.
            return depth < len(path) or reads_target
        if not isinstance(child, Container):
            return False
        node = child
    return False


def _finish_job_config(
    config: DictConfig,
    parsed: list[Override],
    values: list[Override],
    composition: GroupComposition,
    config_name: str,
    runtime_set: bool,
) -> None:
    """Part 2 of ``ConfigLoaderImpl._load_configuration_impl`` (Hydra 1.3), line for line:
    the value overrides, then ``hydra.overrides``, ``hydra.runtime`` and ``hydra.job``
    (``runtime_set``: the choices and sources are set already)."""
    ConfigLoaderImpl._apply_overrides_to_config(values, config)
    app_overrides = []
    for override in parsed:
        if override.is_hydra_override():
            config.hydra.overrides.hydra.append(override.input_line)
        else:
            config.hydra.overrides.task.append(override.input_line)
            app_overrides.append(override)
    with open_dict(config.hydra):
        if not runtime_set:
            config.hydra.runtime.choices.update(composition.choices)
        for key in config.hydra.job.env_copy:
            config.hydra.job.env_set[key] = os.environ[key]
    config.hydra.runtime.version = hydra_version
    config.hydra.runtime.version_base = version.getbase()
    config.hydra.runtime.cwd = os.getcwd()
    if not runtime_set:
        config.hydra.runtime.config_sources = composition.sources
    if "name" not in config.hydra.job:
        config.hydra.job.name = JobRuntime().get("name")
    config.hydra.job.override_dirname = get_overrides_dirname(
        overrides=app_overrides,
        kv_sep=config.hydra.job.config.override_dirname.kv_sep,
        item_sep=config.hydra.job.config.override_dirname.item_sep,
        exclude_keys=config.hydra.job.config.override_dirname.exclude_keys,
    )
    config.hydra.job.config_name = config_name
