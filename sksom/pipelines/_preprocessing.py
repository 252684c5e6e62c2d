"""The preprocessing chain shared by the hierarchy and the baselines."""

from sklearn.preprocessing import StandardScaler

from ..preprocessing import (
    DynamicsAugmenter,
    EgoCentricTransformer,
    ForeshorteningDepth,
    FrameFlattener,
    FrameWise,
    JointSelector,
    LinkScaler,
    LostTrackingInterpolator,
    MovingPoseDescriptor,
)
from ..skeleton import get_layout

__all__ = ["make_preprocessing"]

# A bone's true length in a sequence of 2-D keypoints: the 90 % quantile of its lengths in
# the image, which resists a few frames where the estimator stretched it (leave-one-subject-
# out on MSR-Action3D's training subjects seen by a pinhole camera: 0.854 against 0.826
# with the longest and 0.847 with the 75 % quantile; benchmarks/pose_estimators.py).
_TRUE_LENGTH_QUANTILE = 0.9

# The roles that define the ego-centred frame (EgoCentricTransformer).
_EGO_ROLES = ("origin", "left_hip", "right_hip")


def _has_ego_roles(layout):
    return all(layout.has_role(role) for role in _EGO_ROLES)


def default_link_scaling(layout):
    """Whether a layout's skeletons get link scaling by default: 3-D layouts with bones.

    In 2-D keypoints a bone's length in the image is its length times its
    foreshortening: the only trace of the depth the image lost. Scaling it to
    a standard length removes it; left out on MSR-Action3D seen by a pinhole
    camera, the default hierarchy without an ego frame scores 0.816 against
    0.785 with it, by leave-one-subject-out on the training subjects
    (``benchmarks/pose_estimators.py --part select``).
    """
    return layout is not None and len(layout.bones) > 0 and layout.n_dims != 2


def _ego_method(ego, layout):
    """The thesis's frame needs an origin off the hip line; on it (a pose estimator's hip
    centre, the midpoint of its hips) the robust frame takes its place."""
    hips = {*layout.role_joints("left_hip"), *layout.role_joints("right_hip")}
    on_hip_line = set(layout.role_joints("origin")) <= hips
    return "robust" if ego == "thesis" and on_hip_line else ego


def make_preprocessing(
    *,
    layout="msr_action3d",
    clean=True,
    ego="thesis",
    per_sequence=True,
    link_scaling=None,
    joints=None,
    n_joints=None,
    foreshortening=False,
    dynamics=(0, 1, 2),
    window_length=None,
    standardize=True,
):
    """The steps from raw skeletons to standardised feature frames.

    Returns ``(name, transformer)`` pairs in the order of the thesis's
    preprocessing layer — repair lost tracking, ego-centred coordinates,
    link-length scaling, attention, [the depth of 2-D bones], dynamics — then flattening and
    frame-wise standardisation. Both :func:`make_action_pipeline` and
    :func:`make_svm_baseline` start with these steps, so that models
    compared are given the same features.

    Parameters
    ----------
    layout : str, SkeletonLayout or None, default="msr_action3d"
        Layout of the raw skeletons. Steps that need what a layout lacks are
        left out, so that any data works with the defaults: a layout without
        the roles ``origin``, ``left_hip`` and ``right_hip`` (such as
        ``SkeletonLayout.generic(n_joints)``) gets no ego-centred frame, one
        without bones no link scaling. ``None`` is for data without a
        skeleton model, skeleton frames ``(T, J, C)`` or feature frames
        ``(T, F)`` alike: cleaning, dynamics, flattening and standardisation
        only (attention needs a layout).
    clean : bool, default=True
        Interpolate lost-tracking (all-zero) frames.
    ego : {"thesis", "robust"} or None, default="thesis"
        Definition of the ego-centred frame; ``None`` keeps sensor coordinates.
        See ``docs/preprocessing.md`` for the measurements behind the default.
        Left out for layouts without the hip roles (see ``layout``); a layout
        whose origin is the midpoint of its hips (``"coco17"``,
        ``"mediapipe_pose"``) gets ``"robust"`` for ``"thesis"``, whose up
        axis is undefined there. 2-D keypoints get the frame in the image
        plane either way.
    per_sequence : bool, default=True
        Fix the ego frame once per sequence (from averaged reference joints)
        instead of per frame. A per-frame frame turns with the torso, which
        hides bending and twisting actions; a per-sequence frame removes the
        camera's viewpoint but keeps the body's own motion.
    link_scaling : bool or None, default=None
        Rescale every bone to the training subjects' mean length (for
        layouts with bones). ``None``: for 3-D layouts with bones, not for
        2-D ones, whose bones' lengths in the image carry the depth the image
        lost (measured in ``docs/pose_estimators.md``).
    joints : str, list or None, default=None
        Attention: joints or groups to keep (e.g. ``"arms"``); ``None`` keeps all
        unless ``n_joints`` is given.
    n_joints : int, default=None
        Attention by motion energy: keep the ``n_joints`` joints that move most
        in the training data.
    foreshortening : bool, default=False
        For 2-D keypoints: give every joint the depth of its bone, from how
        much shorter than in its sequence's longest frames the image shows it
        (:class:`~sksom.preprocessing.ForeshorteningDepth`, step ``depth``,
        the longest being the 90 % quantile). An error for 3-D layouts, whose
        depth is measured.
    dynamics : tuple of int or "moving_pose", default=(0, 1, 2)
        Orders to keep: positions (0), velocities (1), accelerations (2)
        (:class:`~sksom.preprocessing.DynamicsAugmenter`); or
        ``"moving_pose"``: the pose centred on the hip, smoothed over five
        frames, with its velocity and acceleration, each scaled to unit norm
        in every frame and weighted (Zanfir et al. 2013,
        :class:`~sksom.preprocessing.MovingPoseDescriptor`), which makes the
        three parts weigh the same whatever the units and frame rate.
    window_length : int, default=None
        Savitzky-Golay window (frames) of the dynamics: positions and
        derivatives then come from a local polynomial fit instead of plain
        differences (not with ``dynamics="moving_pose"``, which smooths on its
        own). The ``dynamics`` step's own parameter of that name.
    standardize : bool, default=True
        Standardise every feature over all training frames.

    Returns
    -------
    steps : list of (str, transformer)

    Examples
    --------
    >>> from sksom.pipelines import make_preprocessing
    >>> [name for name, _ in make_preprocessing(joints="arms", dynamics=(0, 1))]
    ['clean', 'ego', 'links', 'attention', 'dynamics', 'flatten', 'scale']
    >>> from sksom.skeleton import SkeletonLayout
    >>> [name for name, _ in make_preprocessing(layout=SkeletonLayout.generic(4))]
    ['clean', 'dynamics', 'flatten', 'scale']
    """
    skeleton = None if layout is None else get_layout(layout)
    # Only the first step is given the layout; its output carries it to the later steps
    # (layout=None: read it from the frames), reduced by the attention if there is one.
    steps = []
    if clean:
        steps.append(("clean", LostTrackingInterpolator(layout=None)))
    if ego is not None and skeleton is not None and _has_ego_roles(skeleton):
        method = _ego_method(ego, skeleton)
        steps.append(
            ("ego", EgoCentricTransformer(layout=None, method=method, per_sequence=per_sequence))
        )
    if link_scaling is None:
        link_scaling = default_link_scaling(skeleton)
    if link_scaling and skeleton is not None and len(skeleton.bones):
        steps.append(("links", LinkScaler(layout=None)))
    if joints is not None or n_joints is not None:
        if skeleton is None:
            raise ValueError(
                "Attention (joints or n_joints) picks joints of a skeleton layout; pass "
                "layout=SkeletonLayout.generic(n_joints) or the data's own layout."
            )
        steps.append(("attention", JointSelector(layout=None, joints=joints, n_joints=n_joints)))
    if foreshortening:
        if skeleton is None or skeleton.n_dims != 2 or not len(skeleton.bones):
            raise ValueError(
                "foreshortening=True recovers the depth of 2-D keypoints' bones; it needs a 2-D "
                f"layout with bones, got {'no layout' if skeleton is None else repr(skeleton.name)}."
            )
        steps.append(("depth", ForeshorteningDepth(quantile=_TRUE_LENGTH_QUANTILE)))
    steps.append(("dynamics", _dynamics_step(dynamics, window_length)))
    steps[0][1].set_params(layout=layout)
    steps.append(("flatten", FrameFlattener()))
    if standardize:
        steps.append(("scale", FrameWise(StandardScaler())))
    return steps


def _dynamics_step(dynamics, window_length):
    if not isinstance(dynamics, str):
        return DynamicsAugmenter(orders=tuple(dynamics), window_length=window_length)
    if dynamics != "moving_pose":
        raise ValueError(f"dynamics must be a tuple of orders or 'moving_pose'; got {dynamics!r}.")
    if window_length is not None:
        raise ValueError(
            "window_length does not apply to dynamics='moving_pose', which smooths itself."
        )
    return MovingPoseDescriptor()
