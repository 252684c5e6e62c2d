"""Helpers shared by the preprocessing transformers."""

import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..skeleton import SkeletonLayout
from ..utils._sklearn_compat import _check_feature_names_in

LAYOUT_CONSTRAINT = [str, SkeletonLayout]

COORDINATE_NAMES = ("x", "y", "z")


def nearest_good_frame(good, offsets):
    """Index of the nearest good frame of the same sequence, -1 where there is none.

    Parameters
    ----------
    good : ndarray of bool, shape (n_frames,)
        Which frames are usable.
    offsets : ndarray of shape (n_sequences + 1,)
        Sequence boundaries of the packed frames.

    Returns
    -------
    previous, following, nearest : ndarray of int, shape (n_frames,)
        For every frame the closest good frame at or before it, at or after it
        and the nearer of the two (the earlier on a tie); -1 where the
        sequence has no such frame.
    """
    n_frames = len(good)
    index = np.arange(n_frames)
    lengths = np.diff(offsets)
    starts = np.repeat(offsets[:-1], lengths)
    ends = np.repeat(offsets[1:], lengths)
    # Running max / min of good indices; a hit outside the frame's own
    # sequence means that sequence has no good frame on that side.
    previous = np.maximum.accumulate(np.where(good, index, -1))
    previous = np.where(previous >= starts, previous, -1)
    following = np.minimum.accumulate(np.where(good, index, n_frames)[::-1])[::-1]
    following = np.where(following < ends, following, -1)
    use_previous = (previous >= 0) & ((following < 0) | (index - previous <= following - index))
    nearest = np.where(use_previous, previous, following)
    return previous, following, nearest


def frame_feature_names(estimator, input_features):
    """Names of the input features, shaped like one input frame.

    Given ``input_features`` (or ``feature_names_in_``) are used as they are;
    otherwise skeleton frames ``(J, C)`` with a fitted layout (``layout_in_``)
    are named ``joint_quantity`` (``left_hand_x``, ``left_hand_y`` and, in
    3-D, ``left_hand_z``; ``c0``, ``c1``, ... for other ``C``), and anything
    else gets scikit-learn's ``x0, x1, ...``.
    """
    shape = tuple(estimator.frame_shape_in_)
    if input_features is None and not hasattr(estimator, "feature_names_in_"):
        layout = getattr(estimator, "layout_in_", None)
        if layout is not None:
            quantities = (
                COORDINATE_NAMES[: shape[1]]
                if shape[1] in (2, 3)
                else tuple(f"c{k}" for k in range(shape[1]))
            )
            return layout.feature_names(quantities).reshape(shape)
    names = _check_feature_names_in(estimator, input_features)
    return np.asarray(names, dtype=object).reshape(shape)


def joint_or_midpoint(layout, joint):
    """A joint's index, or the tuple of the joints whose midpoint a role is.

    ``joint`` is a name, a role or an index; a role such as COCO's hip centre
    (the midpoint of the hips) gives the tuple of its joints.
    """
    joints = layout.role_joints(joint) if isinstance(joint, str) else [layout.index(joint)]
    return int(joints[0]) if len(joints) == 1 else tuple(int(j) for j in joints)


def row_norms(vectors):
    """Euclidean norms along the last axis."""
    # einsum: numpy's sum over a last axis of length 3 is several times slower.
    return np.sqrt(np.einsum("...c,...c->...", vectors, vectors))


def safe_normalize(vectors, norms, usable):
    """Unit vectors where ``usable``, zero vectors elsewhere (no division by zero)."""
    scale = np.divide(1.0, norms, out=np.zeros_like(norms), where=usable)
    return vectors * scale[..., None]


class SameFeatureNamesMixin:
    """``get_feature_names_out`` of steps whose output frame has the input's features."""

    def get_feature_names_out(self, input_features=None):
        """Names of the output features: the input's, unchanged.

        Parameters
        ----------
        input_features : array-like of str, default=None
            Input feature names. By default ``joint_x``, ``joint_y``,
            ``joint_z`` from the fitted layout for skeleton frames, else those
            seen in ``fit`` or ``x0, x1, ...``.

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        return frame_feature_names(self, input_features).ravel()
