"""Online recognition and segmentation of unsegmented skeleton streams.

A fitted action pipeline becomes a frame-by-frame recognizer
(:class:`OnlineActionRecognizer`): causal preprocessing on a trailing window
of frames, the first map's key activations, a sliding window of them
classified by the second map and labelling layer, and a change rule that
emits segments. :func:`segment` does the same offline, :func:`fit_on_windows`
trains the second layer on windows of partial actions, and
:func:`make_action_stream` with the scores below evaluates it all.
"""

from ._metrics import detection_delay, edit_score, frame_accuracy, segment_f1
from ._recognizer import OnlineActionRecognizer
from ._segment import segment
from ._segmenter import Segment
from ._streams import make_action_stream
from ._windows import fit_on_windows, key_windows

__all__ = [
    "OnlineActionRecognizer",
    "Segment",
    "detection_delay",
    "edit_score",
    "fit_on_windows",
    "frame_accuracy",
    "key_windows",
    "make_action_stream",
    "segment",
    "segment_f1",
]
