"""Rescaling of the skeleton's links (bones) to standard lengths."""

import numpy as np
from sklearn.utils import gen_batches

from ..base import BaseSequenceTransformer, PerFrameMixin, SkeletonMixin
from ..utils._docstrings import fill_doc
from ._common import LAYOUT_CONSTRAINT, SameFeatureNamesMixin, row_norms
from ._kernels import scale_links

# Frames per block of the bone-length measurement in fit (about 30 MB of bone vectors
# for 20 joints), instead of bone vectors as large as all the frames.
_FIT_BLOCK = 65536

__all__ = ["LinkScaler"]


@fill_doc
class LinkScaler(SameFeatureNamesMixin, SkeletonMixin, PerFrameMixin, BaseSequenceTransformer):
    """Give every bone a standard length while keeping its direction.

    Walking the kinematic tree from the root to the leaves, each joint is
    placed at its (already placed) parent plus the bone's unit direction
    times the bone's standard length; a root joint stays where it is (in a
    layout with several trees, every root; a layout without bones passes
    the frames through unchanged). This
    is the thesis's link scaling: it removes the differences between tall and
    short actors (and the frame-to-frame jitter of the measured bone
    lengths) and keeps the posture. A bone of length zero (child on its
    parent, e.g. in an all-zero frame) has no direction; it stays of length
    zero, so the output never holds NaN.

    Parameters
    ----------
    %(skeleton_layout)s
        The layout's ``bones`` are walked root to leaves.
    lengths : array-like of shape (n_bones,), default=None
        Standard bone lengths in the order of ``layout.bones``. By default
        they are learned in ``fit``: the mean length of every bone over the
        training frames (frames where the bone has length zero do not count).

    %(skeleton_attributes)s
    lengths_ : ndarray of shape (n_bones,)
        Standard length of each bone of ``layout.bones``.
    bone_names_ : list of str
        ``"parent-child"`` name of each bone.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import LinkScaler
    >>> from sksom.skeleton import SkeletonLayout
    >>> arm = SkeletonLayout("arm", ["shoulder", "elbow", "hand"], [None, 0, 1],
    ...                      roles={"origin": "shoulder"})
    >>> long_arm = np.array([[[0.0, 0, 0], [3, 0, 0], [3, 4, 0]]])
    >>> LinkScaler(layout=arm, lengths=[1.0, 1.0]).fit_transform([long_arm])[0][0]
    array([[0., 0., 0.],
           [1., 0., 0.],
           [1., 1., 0.]])
    """

    _parameter_constraints = {
        "layout": [*LAYOUT_CONSTRAINT, None],
        "lengths": ["array-like", None],
    }

    def __init__(self, *, layout="msr_action3d", lengths=None):
        self.layout = layout
        self.lengths = lengths

    def _fit(self, batch, y):
        self._fit_from_statistics(self._fit_statistics(batch, y))

    def _fit_statistics(self, batch, y=None):
        """Summed lengths and counts of the non-zero bones over ``batch``'s frames.

        Statistics of disjoint parts of the training frames add up to those
        of the whole, so a cluster can reduce them part by part
        (:func:`~sksom.pipelines.fit_pipeline_distributed`).
        """
        n_bones = len(batch.layout.bones)
        total, counted = np.zeros(n_bones), np.zeros(n_bones, dtype=np.int64)
        if self.lengths is None:
            for rows in gen_batches(batch.n_frames, _FIT_BLOCK):
                measured = row_norms(_bone_vectors(batch.frames[rows], batch.layout.bones))
                counted += (measured > 0).sum(axis=0)
                total += measured.sum(axis=0, dtype=np.float64)
        return total, counted

    def _fit_from_statistics(self, statistics):
        """Set the fitted attributes from summed :meth:`_fit_statistics` (after validation)."""
        layout = self.layout_in_
        n_bones = len(layout.bones)
        if self.lengths is None:
            total, counted = statistics
            self.lengths_ = np.divide(total, counted, out=np.zeros(n_bones), where=counted > 0)
        else:
            lengths = np.asarray(self.lengths, dtype=np.float64)
            if lengths.shape != (n_bones,) or not np.all(np.isfinite(lengths) & (lengths >= 0)):
                raise ValueError(
                    f"lengths must be {n_bones} finite non-negative bone lengths in the "
                    f"order of layout {layout.name!r}'s bones; got shape {lengths.shape}."
                )
            self.lengths_ = lengths
        self.bone_names_ = layout.bone_names
        # Read once: the layout builds both from its parents at every access.
        self._bones, self._roots = layout.bones, layout.roots

    def _transform(self, batch):
        frames = np.ascontiguousarray(batch.frames)
        placed = np.empty_like(frames)
        lengths = self.lengths_.astype(frames.dtype)
        scale_links(frames, self._bones, lengths, self._roots, placed)
        return batch.with_frames(placed)


def _bone_vectors(frames, bones):
    # np.take is several times faster than fancy indexing along axis 1.
    vectors = np.take(frames, bones[:, 1], axis=1)
    vectors -= np.take(frames, bones[:, 0], axis=1)
    return vectors
