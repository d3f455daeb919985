"""``prr-bench``: cost of the per-step work, a paper run and a sweep, beside plain numpy."""
