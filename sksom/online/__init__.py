"""Online recognition and segmentation of unsegmented skeleton streams.

:class:`StreamRecognizer` segments real streams: a causal front end (the
moving pose), a head that gives every frame the evidence for each action and
for the background ("no action") -- by default a self-organizing map of the
training frames whose units are labelled by the classes of the frames they
win --, trained on annotated recordings and/or on cut-out actions joined by
realistic transitions, and a duration-aware fixed-lag decoder; every head
and decoder is a choice of this one class. :func:`segment` does it offline,
:func:`~sksom.datasets.make_action_stream` builds streams,
:func:`~sksom.datasets.read_annotated_recording` reads a user's recording, and
the scores below evaluate it all.
"""

# Stream generation lives in sksom.datasets; it stays importable from here, where the
# recognizer's examples use it.
from ..datasets import make_action_stream, reorder_actions
from ._frontend import CausalFrontEnd
from ._metrics import detection_delay, edit_score, frame_accuracy, segment_f1
from ._segment import segment
from ._segmenter import Segment
from ._stream_recognizer import DECODERS, StreamRecognizer, make_stream_front_end

__all__ = [
    "CausalFrontEnd",
    "DECODERS",
    "Segment",
    "StreamRecognizer",
    "detection_delay",
    "edit_score",
    "frame_accuracy",
    "make_action_stream",
    "make_stream_front_end",
    "reorder_actions",
    "segment",
    "segment_f1",
]
