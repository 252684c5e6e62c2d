"""The hierarchy: ordered vectors of first-map trajectories and the labelling layer."""

from ._labelling import MapLabelClassifier
from ._ordered_vector import OrderedVectorEncoder, key_activations

__all__ = ["MapLabelClassifier", "OrderedVectorEncoder", "key_activations"]
