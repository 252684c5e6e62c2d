"""Attention: the selection of the joints that later stages see."""

from numbers import Integral

import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceTransformer, PerFrameMixin, SkeletonMixin
from ..utils._docstrings import fill_doc
from ..utils._sklearn_compat import Interval
from ._common import LAYOUT_CONSTRAINT, frame_feature_names

__all__ = ["JointSelector", "motion_energy"]


def motion_energy(batch):
    """Mean squared displacement of every joint between consecutive frames.

    Differences are taken within sequences only, never across the boundary
    between two sequences.

    Returns
    -------
    energy : ndarray of shape (n_joints,)
    """
    frames = batch.frames
    steps = frames[1:] - frames[:-1]
    within = ~batch.first_frame_mask[1:]
    if not within.any():
        raise ValueError(
            "Choosing joints by motion energy needs at least one sequence with two or more frames."
        )
    return np.square(steps[within], dtype=np.float64).sum(axis=-1).mean(axis=0)


@fill_doc
class JointSelector(SkeletonMixin, PerFrameMixin, BaseSequenceTransformer):
    """Keep a subset of the joints (the thesis's attention mechanism).

    Either the joints are given (``joints``), or the ``n_joints`` joints
    that move most on the training data are chosen in ``fit``. Motion
    energy is the mean squared displacement of a joint between consecutive
    frames; it never looks at labels (``y`` is ignored), so selecting joints
    inside a cross-validation loop leaks nothing. Place the selector after
    :class:`EgoCentricTransformer` so that the energy measures movement of
    the limbs relative to the body, not the walk of the whole body.

    Parameters
    ----------
    %(skeleton_layout)s
        After a :class:`JointSelector`, the frames carry the reduced layout.
    joints : str, int or sequence of str / int, default=None
        Joints to keep, in the order given: joint names, indices, roles or
        layout groups such as ``"left_arm"``, ``"arms"``, ``"torso"``.
        Exclusive with ``n_joints``.
    n_joints : int, default=None
        Number of joints to choose by motion energy on the training frames;
        kept in the layout's order. With neither option all joints are kept.

    %(skeleton_attributes)s
    joints_ : ndarray of int
        Indices of the kept joints in the input layout.
    layout_ : SkeletonLayout
        Layout of the output frames (the subset of the input layout); the
        output carries it, so later skeleton steps use it without being told.
    motion_energy_ : ndarray of shape (n_joints_in,)
        Motion energy of every input joint on the training data; only when
        ``n_joints`` is given.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import JointSelector
    >>> seq = np.zeros((5, 20, 3))
    >>> seq[:, 12] = np.arange(5.0)[:, None]  # only the left hand moves
    >>> selector = JointSelector(n_joints=1).fit([seq])
    >>> selector.layout_.joints
    ('left_hand',)
    >>> JointSelector(joints="left_arm").fit([seq]).joints_.tolist()
    [1, 8, 10, 12]
    """

    _parameter_constraints = {
        "layout": [*LAYOUT_CONSTRAINT, None],
        "joints": [str, Integral, "array-like", None],
        "n_joints": [Interval(Integral, 1, None, closed="left"), None],
    }

    def __init__(self, *, layout="msr_action3d", joints=None, n_joints=None):
        self.layout = layout
        self.joints = joints
        self.n_joints = n_joints

    def _fit(self, batch, y):
        layout = batch.layout
        if self.joints is not None and self.n_joints is not None:
            raise ValueError("Give either joints or n_joints, not both.")
        if self.joints is not None:
            joints = layout.indices(self.joints)
        elif self.n_joints is not None:
            if self.n_joints > layout.n_joints:
                raise ValueError(
                    f"n_joints={self.n_joints} exceeds the {layout.n_joints} joints of "
                    f"layout {layout.name!r}."
                )
            self.motion_energy_ = motion_energy(batch)
            ranked = np.argsort(-self.motion_energy_, kind="stable")
            joints = np.sort(ranked[: self.n_joints])
        else:
            joints = np.arange(layout.n_joints)
        self.joints_ = joints
        self.layout_ = layout.subset(joints)

    def _transform(self, batch):
        return batch.with_frames(np.take(batch.frames, self.joints_, axis=1), layout=self.layout_)

    def get_feature_names_out(self, input_features=None):
        """Names of the kept joints' features.

        Parameters
        ----------
        input_features : array-like of str, default=None
            Input feature names; by default from the fitted layout.

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        return frame_feature_names(self, input_features)[self.joints_].ravel()
