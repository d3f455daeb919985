"""``prr-run``'s sweeper (``hydra/sweeper=prr``, the default in ``conf/config.yaml``, with the
basic sweeper's keys ``params`` and ``max_batch_size``): Hydra's basic sweeper, every sweep
syntax included (lists, ``range``, ``choice``, ``glob``, ``hydra.sweeper.params``), with

- the whole sweep checked before its first job by ``prr-run``'s own override check
  (:func:`prr_experiments.overrides.check_overrides`: an unknown key refuses the sweep),
  and by the compositions of a few combinations of config-group choices that name every
  option of the sweep (:meth:`~._composition.PrecomposedConfigLoader.check_sweep`; every
  combination where one fails) instead of Hydra's composition of every job
  (``Sweeper.validate_batch_is_legal``, serial, before any job runs);
- its launcher handed those compositions: the launcher's config loader
  (:class:`~._composition.PrecomposedConfigLoader`) composes a job by applying its value
  overrides to a copy of its group composition (made once per distinct combination, the others
  where their first job runs);
- the joblib launcher's workers started while the sweep is checked;
- Hydra's basic and joblib launchers running each job through ``prr-run``'s job runner
  (:mod:`._launchers`, :mod:`._job`: the same files and callbacks for less work).

A job whose composition fails is that job's ``invalid_config`` result (under every launcher);
the sweep's other jobs run.
"""

import sys

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.plugins import Plugins
from hydra.errors import ConfigCompositionException
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig

from hydra_plugins.prr_sweeper._composition import PrecomposedConfigLoader
from hydra_plugins.prr_sweeper._launchers import WorkerLost, lean_launcher
from prr_experiments.overrides import COMPOSITION_ERRORS, check_overrides, explain


class PrrSweeper(BasicSweeper):
    """See the module docstring.

    Parameters
    ----------
    max_batch_size : int, optional
        Jobs handed to the launcher at a time (all of them when None).
    params : dict, optional
        Sweep overrides by key (``key: v1,v2``), before the command line's.
    """

    def __init__(self, max_batch_size: int | None, params: dict | None = None) -> None:
        # BasicSweeper.__init__'s attributes, set here: it calls super(BasicSweeper, self),
        # which fails once Hydra's plugin scan has executed its module a second time.
        self.overrides = None
        self.batch_index = 0
        self.max_batch_size = max_batch_size
        self.params = params if params is not None else {}
        self.hydra_context = None
        self.config = None
        self.launcher = None
        self.loader = None

    def setup(
        self, *, hydra_context: HydraContext, task_function: TaskFunction, config: DictConfig
    ) -> None:
        self.config = config
        self.loader = PrecomposedConfigLoader(hydra_context.config_loader)
        self.hydra_context = HydraContext(
            config_loader=self.loader, callbacks=hydra_context.callbacks
        )
        launcher = Plugins.instance().instantiate_launcher(
            hydra_context=self.hydra_context, task_function=task_function, config=config
        )
        self.launcher = lean_launcher(launcher, self.hydra_context, task_function, config)

    def sweep(self, arguments: list[str]):
        """Check the whole sweep's overrides, then Hydra's basic sweep; a joblib worker that
        dies ends it there, the finished jobs kept (the end-of-sweep callback then reports
        them, lists the others as unfinished and says how to resume)."""
        problem = check_overrides(self._parse_config() + list(arguments))
        if problem:
            raise ConfigCompositionException(problem)
        start_workers = getattr(self.launcher, "start_workers", None)
        if start_workers is not None:
            start_workers()  # while the sweep is checked (the joblib launcher's)
        try:
            return super().sweep(arguments)
        except WorkerLost as lost:
            print(f"prr-run: error: {lost}; the sweep stops here", file=sys.stderr, flush=True)
            return []

    def validate_batch_is_legal(self, batch) -> None:
        """The group compositions that name every option of ``batch`` (Hydra composes every
        job here; :meth:`~._composition.PrecomposedConfigLoader.check_sweep`); the jobs found
        unable to be composed are said on stderr, and every job that cannot be composed
        becomes ``invalid_config`` when its launcher reaches it."""
        assert self.config is not None
        failures: dict[str, int] = {}
        keys = []
        for overrides in batch:
            try:
                keys.append(self.loader.group_key(self.config, list(overrides)))
            except COMPOSITION_ERRORS as error:
                keys.append(None)
                failures[explain(error)] = failures.get(explain(error), 0) + 1
        errors = self.loader.check_sweep(
            (key for key in keys if key is not None),
            getattr(self.launcher, "compose_groups", None),  # the joblib launcher's workers
        )
        for key in keys:
            if key in errors:
                reason = explain(errors[key])
                failures[reason] = failures.get(reason, 0) + 1
        for reason, count in failures.items():
            jobs = f"{count} job{'s' * (count != 1)} of {len(batch)}"
            print(f"prr-run: {jobs} cannot be composed (invalid_config): {reason}", file=sys.stderr)
