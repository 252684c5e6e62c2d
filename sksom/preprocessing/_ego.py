"""The ego-centred (body-centred) coordinate frame."""

from functools import partial

import numpy as np

from ..base import BaseSequenceTransformer, SkeletonMixin
from ..utils._docstrings import fill_doc
from ..utils._search_space import Categorical
from ..utils._sklearn_compat import StrOptions
from ._common import (
    LAYOUT_CONSTRAINT,
    SameFeatureNamesMixin,
    joint_or_midpoint,
    nearest_good_frame,
    row_norms,
    safe_normalize,
)

__all__ = ["EgoCentricTransformer", "ego_axes", "image_axes"]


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


def image_axes(origin, left_hip, right_hip, up_joint):
    """Body-centred axes in the image plane, scaled by the torso, from reference points.

    The 2-D ego-centred frame: X along the hips (right to left), Y normal to
    them on the side of ``up_joint`` (whichever way the image's rows run), both
    divided by the torso's length ``|up_joint - origin|``, which sets the
    scale that a camera's distance changes.

    Parameters
    ----------
    origin, left_hip, right_hip, up_joint : ndarray of shape (n, 2)
        Positions of the reference points in ``n`` frames.

    Returns
    -------
    axes : ndarray of shape (n, 2, 2)
        ``axes[i, :, k]`` is the k-th axis (X, Y) of frame ``i`` over the
        torso's length: ``(p - origin) @ axes[i]`` are the body-centred
        coordinates of ``p``, in torsos; zeros where not ``good``.
    good : ndarray of bool, shape (n,)
        Frames whose points define a frame: no hip or up point exactly at
        ``(0, 0)`` (where a lost point is), a hip vector and a torso longer
        than a small fraction of the body's extent, and an up point off the
        hip line.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing._ego import image_axes
    >>> axes, good = image_axes(*np.array([[[2.0, 2]], [[3, 2]], [[1, 2]], [[2, 0]]]))
    >>> axes[0] * 2, good  # image rows run down: up is -y, the torso 2 long
    (array([[ 1.,  0.],
           [ 0., -1.]]), array([ True]))
    """
    across = left_hip - right_hip
    across_norm = row_norms(across)
    up = up_joint - origin
    torso = row_norms(up)
    extent = np.maximum.reduce([row_norms(j - origin) for j in (left_hip, right_hip, up_joint)])
    tol = np.sqrt(np.finfo(origin.dtype).eps) * extent
    x_axis = safe_normalize(across, across_norm, across_norm > tol)
    normal = np.stack([-x_axis[:, 1], x_axis[:, 0]], axis=1)
    height = np.einsum("nc,nc->n", up, normal)
    missing = np.logical_or.reduce(
        [~joint.any(axis=1) for joint in (left_hip, right_hip, up_joint)]
    )
    good = (across_norm > tol) & (np.abs(height) > tol) & ~missing
    scale = np.divide(1.0, torso, out=np.zeros_like(torso), where=good)
    y_axis = normal * np.where(height < 0, -scale, scale)[:, None]
    axes = np.stack([x_axis * scale[:, None], y_axis], axis=-1)
    return axes, good


@fill_doc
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

    **2-D keypoints** ``(T, J, 2)`` (a 2-D layout, such as ``"coco17"``) get
    the ego-centred frame in the image plane (:func:`image_axes`): the origin
    at the hip centre, X along the hips, Y normal to them towards the ``up``
    joint, and the coordinates divided by the torso's length, since a person's
    size in the image changes with the distance from the camera. Both methods
    give this frame (the thesis's Z needs depth); rotating, translating and
    scaling the image leaves the output unchanged.

    **Midpoint roles.** A layout whose origin is the midpoint of its hips (a
    pose estimator's hip centre, COCO's and MediaPipe's) has its origin on
    the hip line, where the thesis's Z is undefined: ``method="thesis"`` is
    an error there, ``"robust"`` works (:func:`~sksom.pipelines.make_preprocessing`
    chooses it for such layouts).

    **Degenerate frames.** When the reference joints do not define a frame
    (coincident hips, an "up" vector along the hip line, a hip or up joint
    reported at exactly ``(0, 0, 0)`` as sensors do for lost joints, an
    all-zero frame),
    the frame borrows the axes of the nearest good frame of its own sequence
    (the earlier on a tie); a sequence with no good frame keeps the sensor's
    axes (identity) and is only translated. The output never holds NaN or inf.

    Parameters
    ----------
    %(skeleton_layout)s
        It must have the roles ``origin``, ``left_hip`` and ``right_hip`` and,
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

    %(skeleton_attributes)s
    reference_joints_ : dict
        Indices of the ``origin``, ``left_hip``, ``right_hip`` and ``up``
        joints in the layout: an int, or a tuple of the joints whose midpoint
        the role is.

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
        self._check_dims(batch)
        roles = ("origin", "left_hip", "right_hip")
        missing = [r for r in roles if not layout.has_role(r)]
        if missing:
            raise ValueError(
                f"{type(self).__name__}: layout {layout.name!r} has no joint for the "
                f"role(s) {missing}; name them in SkeletonLayout(roles=...)."
            )
        joints = {role: joint_or_midpoint(layout, role) for role in roles}
        up = self.up
        if up is None:
            up = "spine" if layout.has_role("spine") else "neck"
        joints["up"] = joint_or_midpoint(layout, up)
        on_hip_line = set(np.atleast_1d(joints["origin"])) <= {
            joints["left_hip"], joints["right_hip"]
        }  # fmt: skip
        if self.method == "thesis" and on_hip_line and batch.frame_shape[1] == 3:
            raise ValueError(
                f"{type(self).__name__}: the origin of layout {layout.name!r} lies on its hip "
                "line (the midpoint of the hips), where the thesis's up axis (from the hip "
                "line to the origin) is undefined; use method='robust'."
            )
        return joints

    def _check_dims(self, batch):
        if batch.frame_shape[1] not in (2, 3):
            raise ValueError(
                f"{type(self).__name__} needs joint positions with 2 (image) or 3 coordinates "
                f"per joint, got frames of shape {batch.frame_shape}."
            )

    def _transform(self, batch):
        frames = batch.frames
        refs = [
            _point(frames, self.reference_joints_[role])
            for role in ("origin", "left_hip", "right_hip", "up")
        ]
        n_coords = frames.shape[2]
        frame_axes = image_axes if n_coords == 2 else partial(ego_axes, method=self.method)
        if self.per_sequence:
            starts, lengths = batch.offsets[:-1], batch.lengths[:, None]
            means = [np.add.reduceat(r, starts, axis=0) / lengths for r in refs]
            axes, good = frame_axes(*means)
            axes = np.where(good[:, None, None], axes, np.eye(n_coords, dtype=frames.dtype))
            origin, axes = means[0][batch.sequence_index], axes[batch.sequence_index]
        else:
            axes, good = frame_axes(*refs)
            if not good.all():
                nearest = nearest_good_frame(good, batch.offsets)[2]
                axes = np.where(
                    (nearest >= 0)[:, None, None],
                    axes[nearest],
                    np.eye(n_coords, dtype=frames.dtype),
                )
            origin = refs[0]
        ego = np.matmul(frames - origin[:, None], axes)
        return batch.with_frames(ego.astype(frames.dtype, copy=False))


def _point(frames, joints):
    """A reference point of every frame: one joint, or the midpoint of several."""
    if isinstance(joints, tuple):
        return frames[:, list(joints)].mean(axis=1)
    return frames[:, joints]
