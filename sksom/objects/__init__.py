"""Actions involving objects: scenes of an actor and objects, and the hybrid classifier.

A scene pairs a skeleton sequence with the tracks of the objects around it
(:class:`Scene`); :class:`ActorObjectClassifier` recognises the action from
the actor and the object acted on from the hand–object relations
(:func:`hand_object_relations`); :class:`ActorObjectStream` feeds it frame by
frame. Read more in ``docs/objects.md``.
"""

from ._hybrid import ActorObjectClassifier
from ._relations import RELATION_FEATURES, hand_object_relations
from ._scenes import Scene, check_scenes, make_scenes
from ._stream import ActorObjectStream

__all__ = [
    "RELATION_FEATURES",
    "ActorObjectClassifier",
    "ActorObjectStream",
    "Scene",
    "check_scenes",
    "hand_object_relations",
    "make_scenes",
]
