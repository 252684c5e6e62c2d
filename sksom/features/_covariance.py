"""Temporal hierarchy of covariance descriptors (Cov3DJ)."""

from numbers import Integral

import numpy as np

from ..base import BaseSequenceEncoder
from ..utils._docstrings import fill_doc
from ..utils._search_space import Categorical, Int
from ..utils._sklearn_compat import Interval

__all__ = ["CovarianceDescriptor"]


@fill_doc
class CovarianceDescriptor(BaseSequenceEncoder):
    """Covariances of the frame features over a temporal hierarchy of windows.

    The descriptor of Hussein et al. (IJCAI 2013, "Cov3DJ"): the sample
    covariance matrix of a frame's features (joint coordinates) over the
    whole sequence says which coordinates move together; level ``l``
    (``0 .. levels - 1``) adds the covariances of ``2**l`` windows of
    ``1 / 2**l`` of the sequence each, so that the descriptor also says
    *when* they move together. With ``overlap`` every level also has the
    windows shifted by half a window (``2**(l + 1) - 1`` windows). Each
    covariance contributes its upper triangle, diagonal included. The
    covariance ignores where the body is (a translation of every frame
    changes nothing) and the descriptor's length does not depend on the
    sequence's.

    Parameters
    ----------
    levels : int, default=3
        Levels of the temporal hierarchy (the paper's L).
    overlap : bool, default=True
        Add the windows shifted by half a window at every level below the
        first.

    %(frame_attributes)s

    Notes
    -----
    A window spans the frames between its start and end times rounded to the
    nearest frame, and at least two frames where the sequence has them (the
    covariance of a single frame is zero). Covariances are normalised by
    ``n - 1``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.features import CovarianceDescriptor
    >>> t = np.linspace(0.0, 1.0, 8)[:, None]
    >>> together = np.hstack([t, 2 * t])        # two features that move together
    >>> cov = CovarianceDescriptor(levels=1).fit([together])
    >>> cov.transform([together]).round(3)      # var(a), cov(a, b), var(b)
    array([[0.122, 0.245, 0.49 ]])
    >>> cov.get_feature_names_out(["a", "b"]).tolist()
    ['w0_a_a', 'w0_a_b', 'w0_b_b']
    """

    _parameter_constraints = {
        "levels": [Interval(Integral, 1, 6, closed="both")],
        "overlap": ["boolean"],
    }

    def __init__(self, levels=3, overlap=True):
        self.levels = levels
        self.overlap = overlap

    def _search_space(self):
        return {"levels": Int(1, 4), "overlap": Categorical([True, False])}

    def _encode(self, batch):
        frames = batch.flat_frames.astype(np.float64, copy=False)
        upper = np.triu_indices(frames.shape[1])
        windows = _windows(self.levels, self.overlap)
        out = np.empty((batch.n_sequences, len(windows), len(upper[0])))
        # One loop step per sequence (never per frame): each step is a few small
        # matrix products, one per window.
        for i, (start, stop) in enumerate(zip(batch.offsets[:-1], batch.offsets[1:], strict=True)):
            sequence = frames[start:stop]
            for w, (begin, end) in enumerate(_frame_bounds(windows, len(sequence))):
                out[i, w] = _covariance(sequence[begin:end])[upper]
        return out.reshape(batch.n_sequences, -1).astype(batch.frames.dtype, copy=False)

    def _feature_names(self, names):
        """``w{window}_{feature}_{feature}``, windows level by level, in time order."""
        rows, cols = np.triu_indices(len(names))
        return [
            f"w{w}_{names[r]}_{names[c]}"
            for w in range(len(_windows(self.levels, self.overlap)))
            for r, c in zip(rows, cols, strict=True)
        ]


def _windows(levels, overlap):
    """``[(start, end), ...]`` as fractions of the sequence's duration, level by level."""
    windows = []
    for level in range(levels):
        length = 1.0 / 2**level
        step = length / 2 if overlap and level > 0 else length
        n_windows = round((1.0 - length) / step) + 1
        windows += [(k * step, k * step + length) for k in range(n_windows)]
    return windows


def _frame_bounds(windows, n_frames):
    """Frame slices of the windows: rounded times, at least two frames inside the sequence."""
    for start, end in windows:
        begin, stop = round(start * n_frames), round(end * n_frames)
        if stop - begin < 2:
            stop = min(max(begin + 2, stop), n_frames)
            begin = max(0, stop - 2)
        yield begin, stop


def _covariance(frames):
    """Sample covariance of the rows (``n - 1`` normalisation; zero for one frame)."""
    centred = frames - frames.mean(axis=0)
    return centred.T @ centred / max(len(frames) - 1, 1)
