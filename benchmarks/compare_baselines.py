"""The SOM hierarchies, the SVM baselines and Moving Pose under one protocol, on the same splits.

Prints accuracy (mean ± std over splits), macro-F1, fit time and predict time
per sequence for every model, and writes a figure of per-class accuracy side
by side. The same job as ``sksom compare``. ``benchmarks/published_baselines.py``
reproduces the published baseline on the paper's protocol, beside the paper's number.

Usage::

    SKSOM_DATA=/path/to/data python -m benchmarks.compare_baselines                      # MSR, cross-subject
    SKSOM_DATA=/path/to/data python -m benchmarks.compare_baselines --cvpr12             # ... the 557 list
    SKSOM_DATA=/path/to/data python -m benchmarks.compare_baselines --protocol thesis --splits 10
    python -m benchmarks.compare_baselines --data generated
"""

import sys

from sksom.cli import main

if __name__ == "__main__":
    args = sys.argv[1:]
    if "--data" not in args:
        args = ["--data", "msr_action3d", *args]
    sys.exit(main(["compare", *args]))
