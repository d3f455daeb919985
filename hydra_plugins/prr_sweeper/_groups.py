"""Part 1 of Hydra's composition (see :mod:`._composition`) for the group overrides of a sweep:
the defaults list (Hydra's ``create_defaults_list``) and the merge of every config it names
(Hydra's ``_compose_config_from_defaults_list``, line for line in :meth:`GroupComposer._merge`),
with what one composition shares with the next done once:

- the configs are read once (:class:`SweepRepository`; Hydra deep-copies its whole repository,
  the ConfigStore's every schema included, and parses every file again, for each one);
- the merged config after a prefix of the defaults list that several of the sweep's lists
  begin with (Hydra's own configs, the schemas; up to where the group choices part them) is
  kept and continued from (:meth:`GroupComposer.plan`). The merge after a prefix depends on
  the configs of the prefix alone; a defaults list naming a config twice is merged whole;
- the defaults tree skips the work Hydra does for nothing (:func:`_interpolation_maps_when_used`).

Kept objects are pickled and each use unpickles a new copy (equal to ``copy.deepcopy`` and a
few times faster). A sweep with ``hydra.searchpath`` (it changes the sources) never comes
here: Hydra composes its jobs itself.
"""

# No `from __future__ import annotations`: Hydra's plugin scan imports this module before it
# is in sys.modules, where dataclasses cannot resolve string annotations.
import copy
import pickle
import sys
from contextlib import contextmanager
from dataclasses import dataclass, replace

from hydra._internal import defaults_list as hydra_defaults_list
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra._internal.config_repository import IConfigRepository
from hydra._internal.defaults_list import create_defaults_list
from hydra.conf import ConfigSourceInfo
from hydra.core.object_type import ObjectType
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import ConfigCompositionException
from hydra.plugins.config_source import ConfigResult
from omegaconf import DictConfig, OmegaConf, flag_override, open_dict, read_write
from omegaconf.errors import OmegaConfBaseException

#: A job's group overrides as typed, in order, with the primary config's name.
GroupKey = tuple[str, tuple[str, ...]]


@dataclass(frozen=True)
class GroupComposition:
    """Part 1 of Hydra's composition for one set of group overrides.

    Parameters
    ----------
    config : bytes
        The merged config, pickled, before any value override (struct, ``hydra`` writable).
    config_with_runtime : bytes
        The same with ``hydra.runtime.choices`` and ``hydra.runtime.config_sources`` already
        set (Hydra sets them after the value overrides; :func:`._composition._commutes` says
        when setting them before gives the same config).
    task : bytes
        The same without ``hydra``: a job's task config before its value overrides (Hydra's
        ``run_job`` deep-copies the job's whole config and deletes ``hydra``).
    choices : dict
        Hydra's ``known_choices``: every config group's option (``hydra.runtime.choices``).
    sources : list of ConfigSourceInfo
        The config search path it was composed from (``hydra.runtime.config_sources``).
    """

    config: bytes
    config_with_runtime: bytes
    task: bytes
    choices: dict
    sources: list


@dataclass(frozen=True)
class _Plan:
    defaults: list  # Hydra's ResultDefaults, in merge order
    choices: dict
    sources: list


def frozen(config):
    """A snapshot of ``config`` for fresh copies: pickled (a copy is then one
    ``pickle.loads``, much cheaper than Hydra's deep copy), or a deep copy where pickle cannot
    name one of its classes (in a SLURM array task Hydra's plugin scan imports its core
    plugins' modules again after the ConfigStore was restored, so a structured config's class,
    e.g. ``BasicSweeperConf``, is no longer the one its module exports)."""
    try:
        return pickle.dumps(config)
    except (pickle.PicklingError, AttributeError, TypeError):
        return copy.deepcopy(config)


def thawed(frozen):
    """A new copy of what :func:`frozen` kept."""
    return pickle.loads(frozen) if isinstance(frozen, bytes) else copy.deepcopy(frozen)


class SweepRepository(IConfigRepository):
    """The configs a sweep's group compositions read: Hydra's repository, copied once, each
    config read once and kept pickled; :meth:`composition_cache` is one composition's view."""

    def __init__(self, repository: IConfigRepository) -> None:
        self._repository = copy.deepcopy(repository)
        self._read: dict = {}  # config path -> (ConfigResult without its config, pickled config)

    def composition_cache(self) -> "CompositionRepository":
        return CompositionRepository(self)

    def fresh(self, config_path: str) -> ConfigResult | None:
        """A new copy of what Hydra reads at ``config_path`` (None where it finds nothing)."""
        if config_path not in self._read:
            result = self._repository.load_config(config_path=config_path)
            self._read[config_path] = (
                None if result is None else (replace(result, config=None), frozen(result.config))
            )
        read = self._read[config_path]
        if read is None:
            return None
        template, config = read
        return replace(template, config=thawed(config), header=dict(template.header))

    def load_config(self, config_path: str) -> ConfigResult | None:
        return self.fresh(config_path)

    def initialize_sources(self, config_search_path) -> None:
        raise RuntimeError("a sweep with hydra.searchpath is composed by Hydra itself")

    def get_schema_source(self):
        return self._repository.get_schema_source()

    def group_exists(self, config_path: str) -> bool:
        return self._repository.group_exists(config_path)

    def config_exists(self, config_path: str) -> bool:
        return self._repository.config_exists(config_path)

    def get_group_options(self, group_name: str, results_filter=ObjectType.CONFIG) -> list[str]:
        return self._repository.get_group_options(group_name, results_filter)

    def get_sources(self):
        return self._repository.get_sources()


class CompositionRepository(SweepRepository):
    """One composition's configs: each a new copy the first time it is read, then that same
    object, as Hydra's per-composition ``CachingConfigRepository`` gives."""

    def __init__(self, sweep: SweepRepository) -> None:
        self._repository = sweep._repository
        self._sweep = sweep
        self._cache: dict = {}

    def load_config(self, config_path: str) -> ConfigResult | None:
        if config_path not in self._cache:
            self._cache[config_path] = self._sweep.fresh(config_path)
        return self._cache[config_path]


def _entry(default) -> tuple:
    """What ``_load_single_config`` reads of a defaults-list entry."""
    return default.config_path, default.package, default.primary


class GroupComposer:
    """Part 1 of Hydra's composition for the group keys of one sweep (module docstring).

    Parameters
    ----------
    loader : ConfigLoaderImpl
        Hydra's loader.
    merged : dict, optional
        Another composer's :meth:`kept_merges` over the same configs, to continue from.
    """

    def __init__(self, loader: ConfigLoaderImpl, merged: dict | None = None) -> None:
        self.loader = loader
        self.repository = SweepRepository(loader.repository)
        self._plans: dict = {}  # GroupKey -> _Plan
        self._shared: set = set()  # defaults-list prefixes (entry tuples) to keep
        self._states: dict = dict(merged or {})  # kept prefix -> the merged config after it

    def kept_merges(self) -> dict:
        """The merged configs kept so far (prefix -> pickled config), for a composer in
        another process (a joblib worker composing what the sweep left to it)."""
        return {prefix: state for prefix, state in self._states.items() if isinstance(state, bytes)}

    def keep_merges(self, merged: dict) -> None:
        """Continue from ``merged`` (another composer's :meth:`kept_merges`) too."""
        for prefix, state in merged.items():
            self._states.setdefault(prefix, state)

    def plan(self, keys) -> dict:
        """The defaults list of each of ``keys``; mark the prefixes to keep (those that at
        least two of the lists begin with and part after). Returns each failing key's error
        (Hydra's exception, as its composition would raise it)."""
        errors, counts = {}, {}
        for key in keys:
            if key in self._plans:
                continue
            try:
                self._plans[key] = self._defaults(*key)
            except (OmegaConfBaseException, ConfigCompositionException) as error:
                errors[key] = error
                continue
            entries = [_entry(default) for default in self._plans[key].defaults]
            for end in range(1, len(entries) + 1):
                prefix = tuple(entries[:end])
                counts[prefix] = counts.get(prefix, 0) + 1
        longest_continuation: dict = {}  # prefix -> lists going on with its commonest next entry
        for prefix, count in counts.items():
            parent = prefix[:-1]
            longest_continuation[parent] = max(longest_continuation.get(parent, 0), count)
        for prefix, count in counts.items():
            if count > 1 and longest_continuation.get(prefix, 0) < count:
                self._shared.add(prefix)  # several lists begin with it, and part (or end) there
        return errors

    def compose(self, key: GroupKey) -> GroupComposition:
        """Part 1 of the composition for ``key``.

        Raises
        ------
        hydra.errors.ConfigCompositionException
            Hydra's composition error.
        """
        if key not in self._plans:
            errors = self.plan([key])
            if errors:
                raise errors[key]
        plan = self._plans.pop(key)
        try:
            config = self._merge(plan.defaults)
            OmegaConf.set_struct(config, True)
            OmegaConf.set_readonly(config.hydra, False)
        except OmegaConfBaseException as error:
            raise ConfigCompositionException().with_traceback(sys.exc_info()[2]) from error
        plain = frozen(config)
        set_runtime_sources(config, plan.choices, plan.sources)
        with_runtime = frozen(config)
        with read_write(config), open_dict(config):
            del config["hydra"]
        return GroupComposition(plain, with_runtime, frozen(config), plan.choices, plan.sources)

    def _defaults(self, config_name: str, groups: tuple) -> _Plan:
        """``_parse_overrides_and_create_caching_repo`` and ``create_defaults_list`` of
        ``_load_configuration_impl`` (Hydra 1.3), over the sweep's repository."""
        try:
            self.loader.ensure_main_config_source_available()
            parsed = OverridesParser.create().parse_overrides(overrides=list(groups))
            repo = self.repository.composition_cache()
            self.loader._process_config_searchpath(config_name, parsed, repo)
            with _interpolation_maps_when_used():
                defaults = create_defaults_list(
                    repo=repo,
                    config_name=config_name,
                    overrides_list=parsed,
                    prepend_hydra=True,
                    skip_missing=False,  # load_sweep_config composes in RunMode.RUN
                )
        except OmegaConfBaseException as error:
            raise ConfigCompositionException().with_traceback(sys.exc_info()[2]) from error
        sources = [
            ConfigSourceInfo(path=source.path, schema=source.scheme(), provider=source.provider)
            for source in repo.get_sources()
        ]
        return _Plan(defaults.defaults, dict(defaults.overrides.known_choices), sources)

    def _merge(self, defaults: list) -> DictConfig:
        """``ConfigLoaderImpl._compose_config_from_defaults_list`` (Hydra 1.3), continued from
        the longest kept prefix, keeping the merged config at every shared prefix it ends."""
        entries = [_entry(default) for default in defaults]
        whole = len(set(entries)) != len(entries)  # a config named twice: merged whole
        start = 0
        for end in range(len(entries), 0, -1):
            if not whole and tuple(entries[:end]) in self._states:
                start = end
                break
        cfg = thawed(self._states[tuple(entries[:start])]) if start else OmegaConf.create()
        repo = self.repository.composition_cache()
        with flag_override(cfg, "no_deepcopy_set_nodes", True):
            for index in range(start, len(defaults)):
                default = defaults[index]
                loaded = self.loader._load_single_config(default=default, repo=repo)
                try:
                    cfg.merge_with(loaded.config)
                except OmegaConfBaseException as e:
                    raise ConfigCompositionException(  # noqa: B904 - chained as Hydra does
                        f"In '{default.config_path}': {type(e).__name__} raised while"
                        f" composing config:\n{e}"
                    ).with_traceback(sys.exc_info()[2])
                prefix = tuple(entries[: index + 1])
                if not whole and prefix in self._shared:
                    self._states[prefix] = frozen(cfg)
        # A kept state carries the flag flag_override set; restored configs end without it.
        cfg._set_flag("no_deepcopy_set_nodes", None)
        _strip_defaults(cfg)
        return cfg


@contextmanager
def _interpolation_maps_when_used():
    """Hydra's defaults tree, its interpolation maps made only where one is read.

    ``_create_defaults_tree_impl`` makes one at every node of the tree (an OmegaConf config of
    every choice known so far: half of a group composition's time) and reads it only to resolve
    a defaults entry that is an interpolation (``- db: ${db_type}``), one of that node's own
    entries; at a node without one, Hydra's map is never read, and none is made here."""
    make = hydra_defaults_list._create_interpolation_map

    def when_used(overrides, defaults, self_added):
        if any(default.is_interpolation() for default in defaults):
            return make(overrides, defaults, self_added)
        return None

    hydra_defaults_list._create_interpolation_map = when_used
    try:
        yield
    finally:
        hydra_defaults_list._create_interpolation_map = make


def _strip_defaults(cfg) -> None:
    """The end of ``_compose_config_from_defaults_list``: remaining defaults lists removed."""
    if isinstance(cfg, DictConfig):
        if cfg._is_missing() or cfg._is_none():
            return
        with flag_override(cfg, ["readonly", "struct"], False):
            if cfg._get_flag("HYDRA_REMOVE_TOP_LEVEL_DEFAULTS"):
                cfg._set_flag("HYDRA_REMOVE_TOP_LEVEL_DEFAULTS", None)
                cfg.pop("defaults", None)
        for _key, value in cfg.items_ex(resolve=False):
            _strip_defaults(value)


def set_runtime_sources(config: DictConfig, choices: dict, sources: list) -> None:
    """The two statements of Hydra's part 2 that depend on the group composition only."""
    with open_dict(config.hydra):
        config.hydra.runtime.choices.update(choices)
    config.hydra.runtime.config_sources = sources
