"""Actions involving objects: scenes of an actor and objects, and the hybrid classifier.

A scene pairs a skeleton sequence with the tracks of the objects around it
(:class:`Scene`); :class:`ActorObjectClassifier` recognises the action from
the actor and the object acted on from the hand–object relations
(:func:`hand_object_relations`). Read more in ``docs/objects.md``.
"""

from ._hybrid import ActorObjectClassifier
from ._relations import RELATION_FEATURES, hand_object_relations
from ._scenes import Scene, check_scenes, make_scenes

__all__ = [
    "RELATION_FEATURES",
    "ActorObjectClassifier",
    "Scene",
    "check_scenes",
    "hand_object_relations",
    "make_scenes",
]
