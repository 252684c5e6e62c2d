"""The Moving Pose baseline (Zanfir, Leordeanu and Sminchisescu, ICCV 2013) as a Pipeline."""

from sklearn.pipeline import Pipeline

from ..neighbors import FrameVoteClassifier
from ..preprocessing import (
    FrameFlattener,
    LinkScaler,
    LostTrackingInterpolator,
    MovingPoseDescriptor,
)
from ..skeleton import get_layout
from ._preprocessing import default_link_scaling

__all__ = ["make_moving_pose_baseline"]


def make_moving_pose_baseline(
    *,
    layout="msr_action3d",
    n_neighbors=5,
    time_weight=1.0,
    weighting="discriminative",
    alpha=0.75,
    beta=0.6,
    sigma=1.0,
    normalize=True,
    clean=True,
    link_scaling=None,
):
    """The Moving Pose framework: normalised pose with its dynamics, and a frame-vote kNN.

    Steps: repair lost-tracking frames → give every limb the training
    subjects' mean length (:class:`~sksom.preprocessing.LinkScaler`, the
    paper's standard skeleton) → the moving pose descriptor of every frame
    (:class:`~sksom.preprocessing.MovingPoseDescriptor`: pose centred on the
    hip centre, smoothed over 5 frames, with its velocity and acceleration
    weighted by ``alpha`` and ``beta``) → flatten → every frame's nearest
    training frames vote with their discriminative weights
    (:class:`~sksom.neighbors.FrameVoteClassifier`).

    ``alpha`` and ``beta`` are the paper's values. ``normalize``,
    ``n_neighbors`` and ``time_weight`` were chosen by leave-one-subject-out
    cross-validation inside the training subjects of MSR-Action3D's
    cross-subject protocol (``benchmarks/published_baselines.py`` reruns the
    selection and prints it; ``docs/evaluation.md``).

    Parameters
    ----------
    layout : str, SkeletonLayout or None, default="msr_action3d"
        Layout of the raw skeletons. A layout without bones (such as
        ``SkeletonLayout.generic(n_joints)``) skips the link scaling; one
        without an ``origin`` role centres poses on the joints' centroid;
        ``None`` does both, and also takes feature frames ``(T, F)``.
    n_neighbors : int, default=5
        Nearest training frames of every frame.
    time_weight : float, default=1.0
        Weight of a frame's relative position in its sequence in the
        neighbour search (the paper's temporal location); 0 ignores it.
    weighting : {"discriminative", "uniform"}, default="discriminative"
        Vote weight of the training frames.
    alpha, beta : float, default=0.75 and 0.6
        Weights of the velocity and the acceleration.
    sigma : float or None, default=1.0
        Temporal Gaussian smoothing of the pose, in frames.
    normalize : bool, default=True
        Scale pose, velocity and acceleration to unit norm in every frame.
    clean : bool, default=True
        Interpolate lost-tracking (all-zero) frames.
    link_scaling : bool or None, default=None
        Rescale the limbs; by default whenever the layout has bones and is
        3-D (as :func:`make_preprocessing`).

    Returns
    -------
    pipeline : sklearn.pipeline.Pipeline

    Examples
    --------
    >>> from sksom.pipelines import make_moving_pose_baseline
    >>> [name for name, _ in make_moving_pose_baseline().steps]
    ['clean', 'links', 'moving_pose', 'flatten', 'vote']
    """
    if link_scaling is None:
        link_scaling = default_link_scaling(None if layout is None else get_layout(layout))
    steps = []
    if clean:
        steps.append(("clean", LostTrackingInterpolator(layout=None)))
    if link_scaling:
        steps.append(("links", LinkScaler(layout=None)))
    steps += [
        ("moving_pose", MovingPoseDescriptor(alpha=alpha, beta=beta, sigma=sigma,
                                             normalize=normalize)),
        ("flatten", FrameFlattener()),
        ("vote", FrameVoteClassifier(n_neighbors, weighting=weighting, time_weight=time_weight)),
    ]  # fmt: skip
    # The first step is given the layout; its output carries it to the later ones.
    steps[0][1].set_params(layout=layout)
    return Pipeline(steps)
