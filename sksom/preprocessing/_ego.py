"""The ego-centred (body-centred) coordinate frame."""

import numpy as np
from sklearn.utils._param_validation import StrOptions

from ..base import BaseSequenceTransformer, SkeletonMixin
from ..utils._search_space import Categorical
from ._common import (
    LAYOUT_CONSTRAINT,
    SameFeatureNamesMixin,
    check_coordinates,
    nearest_good_frame,
    row_norms,
    safe_normalize,
)

__all__ = ["EgoCentricTransformer", "ego_axes"]


def ego_axes(origin, left_hip, right_hip, up_joint, *, method="robust"):
    """Body-centred axes from reference joint positions.

    Parameters
    ----------
    origin, left_hip, right_hip, up_joint : ndarray of shape (n, 3)
        Positions of the reference joints in ``n`` frames. ``up_joint`` is
        only used by ``method="robust"``.
    method : {"robust", "thesis"}, default="robust"
        ``"thesis"``: Y along the hips (right to left), Z from P, the
        projection of ``origin`` onto the hip line, towards ``origin``.
        ``"robust"``: Y along the hips, Z the direction from ``origin`` to
        ``up_joint`` made orthogonal to Y. Both: X = Y x Z.

    Returns
    -------
    axes : ndarray of shape (n, 3, 3)
        ``axes[i, :, k]`` is the k-th unit axis (X, Y, Z) of frame ``i``; a
        rotation matrix wherever ``good`` holds, zeros elsewhere.
    good : ndarray of bool, shape (n,)
        Frames whose reference joints define a frame: no hip or up joint
        is missing (exactly at the sensor's origin, where sensors put lost
        joints), and the hip vector and the "up" vector after removing its
        hip component are longer than a small fraction of the body's extent.
    """
    across = left_hip - right_hip
    across_norm = row_norms(across)
    extent = np.maximum.reduce([row_norms(j - origin) for j in (left_hip, right_hip, up_joint)])
    tol = np.sqrt(np.finfo(origin.dtype).eps) * extent
    y_axis = safe_normalize(across, across_norm, across_norm > tol)
    if method == "thesis":
        # Z points from P = the foot of the perpendicular from the origin to
        # the hip line, towards the origin: the origin's component off that line.
        up = origin - right_hip
    else:
        up = up_joint - origin
    z_raw = up - np.einsum("nc,nc->n", up, y_axis)[:, None] * y_axis
    z_norm = row_norms(z_raw)
    # Sensors report a joint they lost at (0, 0, 0), where no real joint can be.
    used = (left_hip, right_hip) if method == "thesis" else (left_hip, right_hip, up_joint)
    missing = np.logical_or.reduce([~joint.any(axis=1) for joint in used])
    good = (across_norm > tol) & (z_norm > tol) & ~missing
    z_axis = safe_normalize(z_raw, z_norm, good)
    y_axis = np.where(good[:, None], y_axis, 0)
    x_axis = np.cross(y_axis, z_axis)
    return np.stack([x_axis, y_axis, z_axis], axis=-1), good


class EgoCentricTransformer(SameFeatureNamesMixin, SkeletonMixin, BaseSequenceTransformer):
    """Express every joint in a body-centred, right-handed coordinate frame.

    The origin is the layout's ``origin`` joint (the hip centre / stomach);
    Y runs along the hips from the right hip to the left hip; X = Y x Z is
    normal to the body's frontal plane and completes a right-handed frame
    (on MSR-Action3D, with its own left / right labels, X points away from
    the sensor). Z ("up") has two definitions:

    ``method="thesis"`` (default)
        The definition of Gharaee (2018): Z points from P, the projection of
        the origin onto the line through the hips, towards the origin. On
        MSR-Action3D the hip centre lies about 12 cm *behind* the hip line and
        only about 1 cm above it, so this Z is nearly horizontal and jitters
        about twice as much from frame to frame as the robust one.
    ``method="robust"``
        Z is the direction from the origin to the ``up`` joint (the spine by
        default), with its component along the hips removed.

    ``docs/preprocessing.md`` measures both, and the choice of the default.

    The result does not depend on where the sensor stands: rotating and
    translating the input leaves the output unchanged.

    **Degenerate frames.** When the reference joints do not define a frame
    (coincident hips, an "up" vector along the hip line, a hip or up joint
    reported at exactly ``(0, 0, 0)`` as sensors do for lost joints, an
    all-zero frame),
    the frame borrows the axes of the nearest good frame of its own sequence
    (the earlier on a tie); a sequence with no good frame keeps the sensor's
    axes (identity) and is only translated. The output never holds NaN or inf.

    Parameters
    ----------
    layout : str, SkeletonLayout or None, default="msr_action3d"
        Skeleton layout of frames that carry none (the user's own arrays);
        frames from another skeleton step carry theirs
        (:class:`~sksom.utils.SkeletonSequences`), which comes first.
        ``None``: only such frames. It
        must have the roles ``origin``, ``left_hip`` and ``right_hip`` and,
        for ``"robust"``, the ``up`` joint.
    method : {"thesis", "robust"}, default="thesis"
        Definition of the Z axis, see above. The thesis's axes jitter more
        between frames, but with one frame per sequence they classify better
        (``docs/preprocessing.md``).
    up : str, default=None
        Joint or role that gives the "up" direction of ``method="robust"``
        (``"spine"``, ``"neck"``, ``"head"``, ...). By default the layout's
        ``spine`` if it has one (measured the most stable on MSR-Action3D),
        else its ``neck``.
    per_sequence : bool, default=True
        If True, fix one frame per sequence, from the reference joints
        averaged over its frames, instead of one per frame. The body's own
        translation, bending and turning within the sequence then stay
        visible; per-frame axes turn with the hips and remove them, which
        costs accuracy (``docs/preprocessing.md``). Per-frame axes suit
        streams, where a sequence's average is not known.

    Attributes
    ----------
    reference_joints_ : dict
        Indices of the ``origin``, ``left_hip``, ``right_hip`` and ``up``
        joints in the layout.
    n_features_in_ : int
        Number of values of a frame (``n_joints * 3``).
    frame_shape_in_ : tuple of int
        ``(n_joints, 3)``.
    layout_in_ : SkeletonLayout
        Layout of the frames seen in ``fit``: the one they carried, else
        ``layout``.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import EgoCentricTransformer
    >>> from sksom.skeleton import SkeletonLayout
    >>> body = SkeletonLayout("body", ["hip", "left_hip", "right_hip", "spine"],
    ...                       [None, 0, 0, 0], roles={"origin": "hip"})
    >>> frame = np.array([[1.0, 1, 0], [2, 1, 0], [0, 1, 0], [1, 1, 1]])
    >>> ego = EgoCentricTransformer(layout=body, method="robust").fit([frame[None]])
    >>> ego.transform([frame[None]])[0][0]
    array([[ 0.,  0.,  0.],
           [ 0.,  1.,  0.],
           [ 0., -1.,  0.],
           [ 0.,  0.,  1.]])
    """

    _parameter_constraints = {
        "layout": [*LAYOUT_CONSTRAINT, None],
        "method": [StrOptions({"robust", "thesis"})],
        "up": [str, None],
        "per_sequence": ["boolean"],
    }

    def __init__(self, *, layout="msr_action3d", method="thesis", up=None, per_sequence=True):
        self.layout = layout
        self.method = method
        self.up = up
        self.per_sequence = per_sequence

    def _search_space(self):
        return {"method": Categorical(("thesis", "robust"))}

    def _fit(self, batch, y):
        self.reference_joints_ = self._reference_joints(batch)

    def _reference_joints(self, batch):
        layout = batch.layout
        check_coordinates(self, batch)
        roles = ("origin", "left_hip", "right_hip")
        missing = [r for r in roles if not layout.has_role(r)]
        if missing:
            raise ValueError(
                f"{type(self).__name__}: layout {layout.name!r} has no joint for the "
                f"role(s) {missing}; name them in SkeletonLayout(roles=...)."
            )
        joints = {role: layout.index(role) for role in roles}
        up = self.up
        if up is None:
            up = "spine" if layout.has_role("spine") else "neck"
        joints["up"] = layout.index(up)
        return joints

    def _transform(self, batch):
        frames = batch.frames
        refs = [
            frames[:, self.reference_joints_[role]]
            for role in ("origin", "left_hip", "right_hip", "up")
        ]
        if self.per_sequence:
            starts, lengths = batch.offsets[:-1], batch.lengths[:, None]
            means = [np.add.reduceat(r, starts, axis=0) / lengths for r in refs]
            axes, good = ego_axes(*means, method=self.method)
            axes = np.where(good[:, None, None], axes, np.eye(3, dtype=frames.dtype))
            origin, axes = means[0][batch.sequence_index], axes[batch.sequence_index]
        else:
            axes, good = ego_axes(*refs, method=self.method)
            if not good.all():
                nearest = nearest_good_frame(good, batch.offsets)[2]
                axes = np.where(
                    (nearest >= 0)[:, None, None], axes[nearest], np.eye(3, dtype=frames.dtype)
                )
            origin = refs[0]
        ego = np.matmul(frames - origin[:, None], axes)
        return batch.with_frames(ego.astype(frames.dtype, copy=False))
