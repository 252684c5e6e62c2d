"""Settings for every test of the repository: the tests write nothing into the source tree.

Hypothesis keeps its example database and caches in ``.hypothesis/`` of the current folder
by default; here they go to sksom's per-user cache folder instead (pytest's own cache is
off, see ``addopts`` in pyproject.toml).
"""

from pathlib import Path

import platformdirs
from hypothesis.configuration import set_hypothesis_home_dir

set_hypothesis_home_dir(Path(platformdirs.user_cache_dir("sksom")) / "hypothesis")
