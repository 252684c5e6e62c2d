"""The change rule: from per-frame class predictions to segments, causally."""

from typing import NamedTuple

import numpy as np

__all__ = ["LabelSegmenter", "Segment"]


def runs(codes):
    """Starts, lengths and codes of the runs of equal consecutive codes (``codes`` non-empty)."""
    if len(codes) == 1:  # a stream's frame: one run, without the searches for changes
        return np.zeros(1, dtype=np.int64), np.ones(1, dtype=np.int64), codes
    starts = np.concatenate([[0], np.flatnonzero(codes[1:] != codes[:-1]) + 1])
    return starts, np.diff(np.append(starts, len(codes))), codes[starts]


class Segment(NamedTuple):
    """One recognised action: frames ``start_frame`` to ``end_frame``, both included.

    ``confidence`` is the mean confidence of the segment's frames that were
    predicted with its label.
    """

    start_frame: int
    end_frame: int
    label: object
    confidence: float


class LabelSegmenter:
    """Turn a stream of predicted class codes into segments, frame by frame.

    A segment of label ``c`` opens once ``c`` has been predicted for
    ``min_length`` consecutive frames; it is then dated back to the first of
    those frames, and the segment before it ends on the frame before. Runs of
    another code shorter than ``min_length`` stay inside the open segment.
    The code ``unknown`` (no prediction, or a confidence below the threshold)
    closes a segment in the same way and opens nothing.

    The work is done run by run (runs of equal codes), so a long stream with
    few changes costs a few steps, and feeding it in any chunks gives the
    same result as feeding it at once.

    Parameters
    ----------
    labels : ndarray of shape (n_classes + 1,)
        Label of every code; the last code is ``unknown``.
    min_length : int
        Frames a new code must persist before it takes over.
    """

    def __init__(self, labels, min_length):
        self.labels = labels
        self.unknown = len(labels) - 1
        self.min_length = min_length
        self.reset()

    def reset(self):
        self.n_frames = 0
        self.closed = []
        self.code, self.start = self.unknown, 0
        self._confidence_sum, self._confidence_count = 0.0, 0
        self._run_code, self._run_start, self._run_length = self.unknown, 0, 0
        self._run_confidence = 0.0

    def feed(self, codes, confidences):
        """Consume the next frames; return the code shown at each of them.

        Parameters
        ----------
        codes : ndarray of int, shape (n,)
            Predicted code of every frame.
        confidences : ndarray of float, shape (n,)
            Confidence of every frame's prediction.

        Returns
        -------
        shown : ndarray of int, shape (n,)
            The open segment's code at every frame (``unknown`` outside segments).
        """
        n, first_frame = len(codes), self.n_frames
        shown = np.empty(n, dtype=np.int64)
        if n == 0:
            return shown
        starts, lengths, run_codes = runs(codes)
        # Runs of one frame each (a frame at a time) total their own confidence.
        totals = confidences if len(starts) == n else np.add.reduceat(confidences, starts)
        for begin, end, code, total in zip(starts, starts + lengths, run_codes, totals):
            self._extend_run(int(code), first_frame + begin, end - begin, float(total))
            if code == self.code:
                shown[begin:end] = code
                self._confidence_sum += total
                self._confidence_count += end - begin
                continue
            takeover = self._run_start + self.min_length - 1 - first_frame
            split = min(max(takeover, begin), end)
            shown[begin:split] = self.code
            if takeover < end:
                self._take_over()
                shown[split:end] = code
        self.n_frames += n
        return shown

    def _extend_run(self, code, start, length, confidence):
        if code == self._run_code and start == self._run_start + self._run_length:
            self._run_length += length
            self._run_confidence += confidence
        else:
            self._run_code, self._run_start = code, start
            self._run_length, self._run_confidence = length, confidence

    def _take_over(self):
        if self.code != self.unknown:
            self.closed.append(self._segment(self._run_start - 1))
        self.code, self.start = self._run_code, self._run_start
        self._confidence_sum = self._run_confidence
        self._confidence_count = self._run_length

    def _segment(self, end_frame):
        return Segment(
            int(self.start),
            int(end_frame),
            self.labels[self.code],
            float(self._confidence_sum / max(self._confidence_count, 1)),
        )

    def open_segment(self):
        """The segment still open at the last frame, or None."""
        if self.code == self.unknown:
            return None
        return self._segment(self.n_frames - 1)
