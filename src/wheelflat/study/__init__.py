"""Many runs: parameter studies and what is built on them, by job: a study's spec (:mod:`.spec`), its cases and
their keys (:mod:`.cases`), their journal (:mod:`.store`), the Dask cluster (:mod:`.cluster`) and tasks
(:mod:`.tasks`), the dataset (:mod:`.dataset`), the signal stage and store (:mod:`.stage`, :mod:`.signals`), the
progress bar (:mod:`.progress`), the study's figures (:mod:`.plots`), and the speed limit (:mod:`.limit`, a
search over runs).

:func:`wheelflat.study.sweep.run_sweep` puts a study together; this package imports nothing heavy.
"""
