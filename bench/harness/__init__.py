"""The benchmark harness that others import: the plan methods' registry (:mod:`.methods`),
one instance's rows (:mod:`.evaluate`, with :mod:`.paths` and :mod:`.lower_bound`), the
guard, the output files (:mod:`.output`), the one parallel runner (:mod:`.executor`) and the
sweep's store (:mod:`.store`). The scripts that run benchmarks are the modules of
:mod:`bench` itself (``compare``, ``sweep``, ``pareto``, ``cetsp``, ...)."""
