"""The hierarchy: ordered vectors of first-map trajectories and the labelling layers."""

from ._labelling import MapLabelClassifier
from ._likelihood import MapLikelihoodClassifier
from ._ordered_vector import OrderedVectorEncoder, key_activations

__all__ = [
    "MapLabelClassifier",
    "MapLikelihoodClassifier",
    "OrderedVectorEncoder",
    "key_activations",
]
