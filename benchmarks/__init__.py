"""sksom's benchmarks: every number in the docs comes from one of these scripts.

They are modules of this package, run from the repository's root as
``python -m benchmarks.<script>`` (``benchmarks/README.md`` lists them), so
that they share :mod:`benchmarks._common` by a plain import.
"""
