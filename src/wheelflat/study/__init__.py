"""Parameter studies, by job: the cases (:mod:`.cases`), their journal (:mod:`.store`), the Dask tasks
(:mod:`.tasks`), the dataset (:mod:`.dataset`) and the progress bar (:mod:`.progress`).

:func:`wheelflat.study.sweep.run_sweep` puts them together; this package imports nothing heavy.
"""
