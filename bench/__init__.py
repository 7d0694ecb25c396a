"""Measurements: the comparison table (``python -m bench.compare``) and the benchmarks
behind the README's figures. Measuring, not passing: tests live in ``tests/``."""
