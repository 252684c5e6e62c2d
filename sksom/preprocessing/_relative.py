"""Relative joint positions: every joint seen from every other joint."""

import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceTransformer, PerFrameMixin, SkeletonMixin
from ..utils._docstrings import fill_doc
from ..utils._sklearn_compat import StrOptions
from ._common import LAYOUT_CONSTRAINT, frame_feature_names, row_norms

__all__ = ["RelativeJointPositions", "joint_pairs"]


def joint_pairs(n_joints):
    """Index pairs ``(i, j)``, ``i < j``, of all joints, row by row.

    Examples
    --------
    >>> from sksom.preprocessing import joint_pairs
    >>> joint_pairs(3).tolist()
    [[0, 1], [0, 2], [1, 2]]
    """
    first, second = np.triu_indices(n_joints, k=1)
    return np.stack([first, second], axis=1).astype(np.intp)


@fill_doc
class RelativeJointPositions(SkeletonMixin, PerFrameMixin, BaseSequenceTransformer):
    """Posture as the positions of all joints relative to each other.

    For every pair of joints ``i < j`` of a skeleton frame ``(J, C)`` the
    output frame holds the difference ``p_i - p_j`` (``kind="difference"``,
    the relative joint positions of Wang et al., CVPR 2012; ``C`` values a
    pair) or the distance ``|p_i - p_j|`` (``kind="distance"``; one value a
    pair). Neither depends on where the body stands: both are invariant to
    translation, and distances are invariant to rotation too. Neither needs
    bones or semantic roles, so they suit any set of tracked points.

    Parameters
    ----------
    kind : {"difference", "distance"}, default="difference"
        What each joint pair contributes.
    layout : str or SkeletonLayout, default=None
        Only names the output features (``left_hand-head_x``,
        ``left_hand-head_d``) of frames that carry no layout (in a pipeline
        they carry the previous step's); joints are ``j0, j1, ...`` without
        any.

    %(frame_layout_attributes)s
    pairs_ : ndarray of shape (n_pairs, 2)
        Joint index pairs of the output, ``n_pairs = J (J - 1) / 2``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import RelativeJointPositions
    >>> frame = np.array([[[0.0, 0, 0], [3, 4, 0], [0, 0, 1]]])  # 1 frame, 3 joints
    >>> RelativeJointPositions(kind="distance").fit_transform([frame])[0]
    array([[5.        , 1.        , 5.09901951]])
    >>> RelativeJointPositions().fit([frame]).get_feature_names_out()[:3].tolist()
    ['j0-j1_x', 'j0-j1_y', 'j0-j1_z']
    """

    _layout_required = False

    _parameter_constraints = {
        "kind": [StrOptions({"difference", "distance"})],
        "layout": [*LAYOUT_CONSTRAINT, None],
    }

    def __init__(self, *, kind="difference", layout=None):
        self.kind = kind
        self.layout = layout

    def _fit(self, batch, y):
        n_joints = batch.frame_shape[0]
        if n_joints < 2:
            raise ValueError(
                f"RelativeJointPositions needs at least two joints a frame, got {n_joints}."
            )
        self.pairs_ = joint_pairs(n_joints)

    def _transform(self, batch):
        frames = batch.frames
        # np.take is several times faster than fancy indexing along axis 1.
        relative = np.take(frames, self.pairs_[:, 0], axis=1)
        relative -= np.take(frames, self.pairs_[:, 1], axis=1)
        if self.kind == "distance":
            return batch.with_frames(row_norms(relative))
        return batch.with_frames(relative.reshape(len(frames), -1))

    def get_feature_names_out(self, input_features=None):
        """Names ``a-b_x`` (differences) or ``a-b_d`` (distances) of joint pairs.

        Parameters
        ----------
        input_features : array-like of str, default=None
            Ignored unless it names the flattened input features; joints are
            named by the fitted layout, else ``j0, j1, ...``.

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        shape = tuple(self.frame_shape_in_)
        if self.layout_in_ is not None:
            joints = self.layout_in_.joints
        elif input_features is not None or hasattr(self, "feature_names_in_"):
            joints = [str(n).rpartition("_")[0] or str(n)
                      for n in frame_feature_names(self, input_features)[:, 0]]  # fmt: skip
        else:
            joints = [f"j{k}" for k in range(shape[0])]
        pairs = [f"{joints[i]}-{joints[j]}" for i, j in self.pairs_]
        if self.kind == "distance":
            return np.array([f"{p}_d" for p in pairs], dtype=object)
        quantities = ("x", "y", "z") if shape[1] == 3 else tuple(f"c{k}" for k in range(shape[1]))
        return np.array([f"{p}_{q}" for p in pairs for q in quantities], dtype=object)
