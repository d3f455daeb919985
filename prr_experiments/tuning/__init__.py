"""Tuning a controller's gains (``prr-tune``), on one condition or several: the search ranges
(:mod:`.search_spaces`) and their sampled-data cap (:mod:`.sampled_cap`), the conditions
(:mod:`.conditions`), each composed once (:mod:`.composition`) and run (:mod:`.runs`), the
normalized error (:mod:`.normalization`), the Optuna objective (:mod:`.objective`) and study
(:mod:`.study`), the ``tuned.json`` record the reports read (:mod:`.record`) and the per-trial
overhead (:mod:`.overhead`). Nothing here imports :mod:`prr_experiments.cli`; importing this
package imports none of its modules (the record and the ranges import no Optuna)."""
