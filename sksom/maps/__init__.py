"""Self-organizing maps: the layers of the hierarchical architecture.

:class:`SOMTransformer` is Kohonen's map (online or batch). Maps share
:class:`~sksom.maps._base.BaseMap`: their ``transform`` outputs (activations,
winner coordinates, indices, distances), quality measures and plots.
"""

from ._base import decay_schedule, grid_coordinates
from ._growing_grid import GrowingGridTransformer
from ._som import SOMTransformer

__all__ = ["GrowingGridTransformer", "SOMTransformer", "decay_schedule", "grid_coordinates"]
