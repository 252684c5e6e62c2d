"""Nearest-neighbour classifiers of sequences over their frames, and their frame search."""

from ._frame_vote import FrameVoteClassifier
from ._search import FrameIndex, nearest_frames

__all__ = ["FrameIndex", "FrameVoteClassifier", "nearest_frames"]
