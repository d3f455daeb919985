"""Tuning a controller's gains over several conditions (``prr-tune --experiment`` or
``--condition``): the conditions (:mod:`.conditions`), the normalized objective
(:mod:`.objective`) and the Optuna study (:mod:`.study`)."""
