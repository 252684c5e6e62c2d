"""Repair of frames where the sensor lost track of the body, and of single missing joints."""

import numpy as np
from sklearn.utils.metaestimators import available_if

from ..base import BaseSequenceTransformer, SkeletonMixin
from ..utils import lost_frame_mask, lost_skeleton_frame_mask, offsets_from_lengths
from ..utils._sequences import _one_sequence_hint, last_frames
from ..utils._sklearn_compat import StrOptions
from ._common import LAYOUT_CONSTRAINT, SameFeatureNamesMixin, nearest_good_frame

__all__ = ["LostTrackingInterpolator"]


def _has_pose_model(cleaner):
    return cleaner.pose_model is not None


class LostTrackingInterpolator(SameFeatureNamesMixin, SkeletonMixin, BaseSequenceTransformer):
    """Replace lost-tracking frames and missing joints from the good frames around them.

    A frame is *lost* when all its values are zero (what depth sensors record
    when they lose the person). In skeleton frames ``(T, J, C)`` a single
    *joint* is missing in a frame when any of its coordinates is NaN or inf
    (what a pose estimator's low confidence, an occlusion or the image's edge
    leave; see :func:`~sksom.utils.mark_missing_joints` for confidences), and
    a frame with no joint left is lost. Every missing joint is rebuilt from
    its own track in its own sequence, never from a neighbouring sequence:
    by a cubic between its good values before and after that keeps the
    velocity each end had (``"cubic"``), linearly between them
    (``"linear"``), by
    copying the nearest one (``"nearest"``), or by holding the last one before
    (``"hold"``, causal: what a live stream can do); at the ends of a sequence
    the only side there is. With ``relative_to="parent"`` (the default) a
    joint with a parent in the layout's tree is filled in its parent's frame:
    its offset from its parent is interpolated (or held), and the joint moves
    with its parent meanwhile, so a hidden hand follows its elbow instead of
    waiting where it was last seen (roots, and every joint of a layout
    without bones, are filled from their own position). A joint that is
    missing in every frame of its sequence sits on its parent in the
    layout's tree (a bone of length zero, which link scaling keeps at zero),
    a root on the mean of the frame's other joints. In feature frames ``(T, F)`` a frame with any NaN or inf is lost.
    The output never holds NaN or inf.

    Put it first in a pipeline, before any step that computes with the joint
    positions.

    Parameters
    ----------
    method : {"cubic", "linear", "nearest", "hold"}, default="cubic"
        How missing joints and lost frames inside a sequence are filled. A
        straight line bends where it meets the track, an acceleration spike
        that the moving pose (normalised) makes the whole frame's; the cubic
        leaves each end of a gap with the velocity it had there (the one-sided
        difference). By leave-one-subject-out on MSR-Action3D's training
        subjects with 10 % of the joints missing in runs, the default
        hierarchy scores 0.881 with it against 0.872 linearly
        (``benchmarks/pose_estimators.py --part filling``).
    relative_to : {"parent"} or None, default="parent"
        Fill a joint's offset from its parent joint (its bone), the parents
        first, or, ``None``, its position. A bone keeps its length and turns
        little over a few frames while the body carries it along: by
        leave-one-subject-out on MSR-Action3D's training subjects seen by a
        pinhole camera with 30 % of the joints missing in runs, the default
        hierarchy scores 0.798 with bones filled linearly against 0.681 with
        positions (``benchmarks/pose_estimators.py --part filling``).
    layout : str, SkeletonLayout or None, default="msr_action3d"
        Layout of skeleton frames that carry none (see
        :class:`~sksom.utils.SkeletonSequences`): it names the output
        features (``left_hand_x``) and travels on with the frames, so as the
        first step of a pipeline it gives every later step its layout.
        Feature frames ``(T, F)`` ignore it.

    pose_model : {"conditional", "blend"} or None, default="blend"
        Also fill a missing joint from the joints seen in its own frame, by a
        Gaussian of the pose (the frame's joints less their mean joint)
        learned in ``fit`` from the training frames filled from their tracks,
        in one pass of summed statistics (so that chunked and distributed
        fits fit it as a whole one does): ``"conditional"`` puts the
        frame's missing joints at its conditional mean given the seen ones;
        ``"blend"`` weighs that against the track's fill by their variances,
        the pose model's conditional one and the track's, which grows with the
        distance to the joint's nearest frame seen times the joint's change
        per frame in the training sequences (its bone's with
        ``relative_to="parent"``), so a short gap trusts the track and a long
        one the pose. ``None`` fills from the tracks only. Skeleton frames
        only; :meth:`transform_last` (the online path) always fills from the
        tracks, causally. By leave-one-subject-out on MSR-Action3D's training
        subjects with 3-D / 2-D joints, 10 % / 30 % of them missing in runs
        (seeds 0, 1, 2), the default hierarchy scores 0.876 / 0.855 / 0.854 /
        0.849 with the blend and 0.874 / 0.843 / 0.833 / 0.791 with the tracks
        only (``benchmarks/pose_estimators.py --part filling``); complete
        frames come out as they went in.

    Attributes
    ----------
    n_features_in_ : int
        Number of values of a frame.
    frame_shape_in_ : tuple of int
        Shape of a frame seen in ``fit``.
    layout_in_ : SkeletonLayout or None
        Layout of the frames seen in ``fit``: the one they carried, else
        ``layout``; the output frames carry it on.
    pose_mean_ : ndarray of shape (n_joints * n_dims,)
        Mean of the training frames' poses, flattened joint after joint
        (with ``pose_model`` only).
    pose_covariance_ : ndarray of shape (n_joints * n_dims, n_joints * n_dims)
        Their covariance, shrunk by a thousandth of its mean variance.
    track_drift_ : ndarray of shape (n_joints,)
        Every joint's root mean square change per frame and coordinate
        between consecutive training frames that see it (what ``"blend"`` reads).

    Raises
    ------
    ValueError
        In ``transform``, naming every sequence that has no good frame at all.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import LostTrackingInterpolator
    >>> seq = np.array([[1.0, 1.0], [0.0, 0.0], [np.nan, 2.0], [4.0, 4.0]])
    >>> LostTrackingInterpolator().fit_transform([seq])[0]
    array([[1., 1.],
           [2., 2.],
           [3., 3.],
           [4., 4.]])

    A joint missing in one frame of a skeleton comes from its own track:

    >>> from sksom.skeleton import SkeletonLayout
    >>> arm = SkeletonLayout("arm", ["shoulder", "hand"], [None, 0], n_dims=2)
    >>> frames = np.array([[[0.0, 0], [1, 0]], [[0, 1], [np.nan, np.nan]], [[0, 2], [3, 2]]])
    >>> LostTrackingInterpolator(layout=arm).fit_transform([frames])[0][1]
    array([[0., 1.],
           [2., 1.]])
    """

    _ensure_finite = False
    _frame_ndim = None
    _layout_required = False

    _parameter_constraints = {
        "method": [StrOptions({"cubic", "linear", "nearest", "hold"})],
        "relative_to": [StrOptions({"parent"}), None],
        "layout": [*LAYOUT_CONSTRAINT, None],
        "pose_model": [StrOptions({"conditional", "blend"}), None],
    }

    def __init__(
        self, *, method="cubic", relative_to="parent", layout="msr_action3d", pose_model="blend"
    ):
        self.method = method
        self.relative_to = relative_to
        self.layout = layout
        self.pose_model = pose_model

    @property
    def _fit_reads_frames(self):
        """Only the pose model learns from the frames (from sums over them); the tracks'
        fill from their shape alone, so without it a chunked or distributed fit fits the
        step on a first chunk."""
        return self.pose_model is not None

    def _fit(self, batch, y):
        if self.pose_model is not None:
            self._fit_from_statistics(self._fit_statistics(batch, y))

    # The pose model is fitted in one pass from sums over the training frames, which add
    # up over parts of them: chunk by chunk (SequencePipeline) or partition by partition
    # on a cluster (fit_pipeline_distributed), as the link scaler's bone lengths are.

    @available_if(_has_pose_model)
    def _fit_statistics(self, batch, y=None):
        """The pose model's sums over ``batch``'s frames; sums over parts add up.

        The poses' count, sums and products ``PᵀP`` (a pose: the track-filled
        frame's joints less their mean joint, flattened; lost frames left
        out), and every joint's summed squared change between consecutive
        frames that see it, with their count. Feature frames ``(T, F)`` have
        none.
        """
        frames = batch.frames
        if frames.ndim != 3:
            return ()
        lost = lost_skeleton_frame_mask(frames)[0]
        filled = self._repaired_joints(batch)[~lost].astype(np.float64, copy=False)
        poses = (filled - filled.mean(axis=1, keepdims=True)).reshape(len(filled), -1)
        drift_squares, drift_counts = _track_drift_sums(self._bones(batch), lost, batch.offsets)
        return (
            np.array(float(len(poses))), poses.sum(axis=0), poses.T @ poses,
            drift_squares, drift_counts,
        )  # fmt: skip

    @available_if(_has_pose_model)
    def _fit_from_statistics(self, statistics):
        """``pose_mean_``, ``pose_covariance_`` and ``track_drift_`` from summed
        :meth:`_fit_statistics` (after validation)."""
        if not statistics:  # feature frames: nothing to model
            return
        count, sums, products, drift_squares, drift_counts = statistics
        self.pose_mean_, self.pose_covariance_ = _pose_gaussian(count, sums, products)
        with np.errstate(divide="ignore", invalid="ignore"):
            self.track_drift_ = np.where(
                drift_counts > 0, np.sqrt(drift_squares / drift_counts), np.inf
            )

    def _bones(self, batch):
        """The frames as the track fills them: with ``relative_to="parent"`` every joint
        with a parent as its offset from it (its bone), else the positions."""
        frames = batch.frames
        if self.relative_to != "parent" or batch.layout is None:
            return frames
        # The track fills bones: their drift, not the body's travel.
        bones = frames.copy()
        parents = np.asarray(batch.layout.parents)
        child = np.flatnonzero(parents >= 0)
        bones[:, child] -= frames[:, parents[child]]
        return bones

    def look_back(self):
        """One frame, for streams whose lost frames were held before (the online front end).

        A good frame is its own output; a lost last frame would borrow the
        nearest good one, arbitrarily far back, so a caller running this on a
        stream's last frames holds the last good frame over lost ones first
        (and every missing joint over its last seen position, as the online
        front end does).

        Returns
        -------
        n_frames : int
        """
        return 1

    def transform_last(self, batch, n_frames=1):
        """The last ``n_frames`` frames of every sequence, each repaired on its own.

        Online, after the caller held lost frames and seen joints, a frame
        can only be left with joints not seen yet in its stream; each frame is
        cleaned as a sequence of one (those joints on their parents), so that
        no output frame depends on a later one, as :meth:`look_back` says.

        Parameters
        ----------
        batch : SequenceBatch
            Validated sequences whose lost frames were held.
        n_frames : int, default=1

        Returns
        -------
        tail : SequenceBatch
        """
        tail = last_frames(batch, n_frames)
        # The causal path keeps its own fill: the pose model is an offline step.
        alone = self._transform(
            tail.with_frames(tail.frames, np.arange(tail.n_frames + 1)), pose=False
        )
        return tail.with_frames(alone.frames)

    def _transform(self, batch, pose=True):
        frames = batch.frames
        if frames.ndim == 3:
            repaired = self._repaired_joints(batch)
            if pose and self.pose_model is not None:
                self._fill_from_pose(repaired, frames, batch.offsets)
            return batch.with_frames(repaired)
        lost = lost_frame_mask(frames)
        if not lost.any():
            return batch.with_frames(frames.copy())
        self._check_hopeless(batch, lost)
        return batch.with_frames(_filled(frames, ~lost, batch.offsets, self.method))

    def _repaired_joints(self, batch):
        """Skeleton frames with every missing joint filled from its own track."""
        frames = batch.frames
        n_frames, n_joints = frames.shape[:2]
        lost, missing = lost_skeleton_frame_mask(frames)
        absent = missing | lost[:, None]
        if not absent.any():
            return frames.copy()
        self._check_hopeless(batch, lost)
        # Every joint's track in every sequence as a sequence of its own, joint after joint.
        tracks = np.ascontiguousarray(np.swapaxes(frames, 0, 1))
        offsets = offsets_from_lengths(np.tile(batch.lengths, n_joints))
        good = ~absent.T.ravel()
        flat = tracks.reshape(n_joints * n_frames, -1)
        repaired = _filled(flat, good, offsets, self.method)
        repaired = np.swapaxes(repaired.reshape(tracks.shape), 0, 1).copy()
        seen = np.add.reduceat(good.reshape(n_joints, n_frames), batch.offsets[:-1], axis=1)
        never = seen == 0
        if never.any():  # (joint, sequence) tracks with no good value
            self._place_unseen(repaired, np.repeat(never, batch.lengths, axis=1).T, batch)
        if self.relative_to == "parent" and batch.layout is not None:
            self._fill_bones(repaired, frames, ~absent, never, batch)
        return repaired

    def _fill_from_pose(self, repaired, frames, offsets):
        """Missing joints, in place, from the seen joints of their frame (the pose model).

        ``"conditional"`` puts them at the fitted Gaussian's conditional mean;
        ``"blend"`` weighs that against the track's fill by their variances:
        the pose model's conditional one, and the track's, which grows with
        the distance to the joint's nearest frame seen (``track_drift_`` per
        frame), so a short gap trusts the track and a long one the pose.
        """
        lost, missing = lost_skeleton_frame_mask(frames)
        missing &= ~lost[:, None]  # a lost frame has no seen joint to condition on
        if not missing.any():
            return
        distance = _distance_to_seen(missing | lost[:, None], offsets)
        n_dims = frames.shape[2]
        flat = repaired.reshape(len(repaired), -1)
        for rows, coords, mean, covariance in _conditionals(
            flat, missing, self.pose_mean_, self.pose_covariance_, n_dims
        ):
            if self.pose_model == "blend":
                joints = coords[::n_dims] // n_dims
                spread = np.repeat(distance[rows][:, joints] * self.track_drift_[joints], n_dims, 1)
                spread = np.minimum(spread, _NO_TRACK * np.sqrt(np.trace(covariance)))
                gain = covariance + np.einsum("ni,ij->nij", spread**2, np.eye(len(coords)))
                residual = np.linalg.solve(gain, (flat[np.ix_(rows, coords)] - mean)[..., None])
                mean = mean + (covariance @ residual)[..., 0]
            flat[np.ix_(rows, coords)] = mean

    def _fill_bones(self, repaired, frames, good, never, batch):
        """Missing joints, in place, at their parent plus their bone filled from its own track.

        Parents come first (topological order), so a joint's bone is measured
        from its parent as repaired; roots keep their own filled positions,
        and joints never seen in a sequence stay on their parent.
        """
        layout = batch.layout
        for joint in layout.topological_order():
            parent = layout.parents[joint]
            if parent < 0 or good[:, joint].all():
                continue
            bone = np.where(good[:, joint, None], frames[:, joint] - repaired[:, parent], 0.0)
            bone = _filled(bone, good[:, joint], batch.offsets, self.method)
            bone[np.repeat(never[joint], batch.lengths)] = 0.0
            fill = ~good[:, joint]  # good joints stay exact, not parent + (joint - parent)
            repaired[fill, joint] = repaired[fill, parent] + bone[fill]

    def _place_unseen(self, frames, unseen, batch):
        """Joints never seen in their sequence on their parent, roots on the others' mean."""
        layout = batch.layout
        parents = layout.parents if layout is not None else (-1,) * frames.shape[1]
        order = layout.topological_order() if layout is not None else range(frames.shape[1])
        seen = ~unseen
        count = seen.sum(axis=1, keepdims=True)
        centroid = np.where(seen[..., None], frames, 0).sum(axis=1) / count
        for joint in order:
            rows = unseen[:, joint]
            parent = parents[joint]
            frames[rows, joint] = frames[rows, parent] if parent >= 0 else centroid[rows]

    def _check_hopeless(self, batch, lost):
        hopeless = np.unique(batch.sequence_index[nearest_good_frame(~lost, batch.offsets)[2] < 0])
        if hopeless.size:
            shown = ", ".join(map(str, hopeless[:10])) + (", ..." if hopeless.size > 10 else "")
            # One skeleton array (T, J, 3) reads as T sequences of J frames (3,): say so.
            padded = batch.kind == "padded"
            hint = _one_sequence_hint(None, batch.frame_shape, 2) if padded else ""
            raise ValueError(
                f"{type(self).__name__}: sequence(s) {shown} have no good frame (every "
                f"frame is all-zero or non-finite); drop them before cleaning.{hint}"
            )

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        return tags


# Pose model: the Gaussian's covariance is shrunk by this share of its mean variance, so
# that a joint whose coordinates are nearly collinear with others still conditions stably.
_POSE_RIDGE = 1e-3
_NO_TRACK = 1e6  # a track's spread where it has none: the pose's, times this


def _pose_gaussian(count, sums, products):
    """Mean and covariance of the frame-centred poses from their count, sums and ``PᵀP``.

    The poses are the track-filled training frames': one Gaussian fitted in
    one pass, so that it sums over parts of the frames. Estimated instead
    from every pair of coordinates over the frames that see both (the
    track's guesses left out), the matrix is not one sample's: clipped to
    be positive semi-definite, it claims exact linear relations between the
    joints that the data do not have, and fills joints farther from the
    truth. Refits with the missing joints at their conditional mean
    (expectation maximisation, several passes) scored within the folds'
    spread of this (``docs/pose_estimators.md``).
    """
    mean = sums / count
    covariance = products / count - np.outer(mean, mean)
    # A pose that never varies (all joints on one point) has no scale: any will do.
    scale = np.trace(covariance) / len(covariance)
    covariance += _POSE_RIDGE * (scale if scale > 0 else 1.0) * np.eye(len(mean))
    return mean, covariance


def _conditionals(flat, missing, mean, covariance, n_dims):
    """For every pattern of missing joints: its frames, their missing coordinates, the
    Gaussian's conditional mean there given the frame's seen joints, and its covariance.

    The Gaussian is of frame-centred poses, blind to where the body is; so the seen joints
    are read relative to the first of them (``reference``), the missing ones predicted
    relative to it and placed back at it. Frames with no joint missing or none seen are
    left out.
    """
    n_joints = missing.shape[1]
    index = np.arange(n_joints * n_dims)
    patterns, inverse = np.unique(missing, axis=0, return_inverse=True)
    for pattern, rows in zip(patterns, _groups(inverse.ravel(), len(patterns)), strict=True):
        if not pattern.any() or pattern.all():
            continue
        reference = np.argmin(pattern)  # the first seen joint
        at_reference = reference * n_dims + index % n_dims
        # Offsets from the reference joint: x - x_r, its mean and covariance.
        mean_r = mean - mean[at_reference]
        cov_r = (
            covariance - covariance[at_reference] - covariance[:, at_reference]
            + covariance[np.ix_(at_reference, at_reference)]
        )  # fmt: skip
        frames = flat[rows]
        seen = ~np.repeat(pattern, n_dims)
        seen[at_reference[:n_dims]] = False  # the reference's own offset is zero
        coords, given = np.flatnonzero(np.repeat(pattern, n_dims)), np.flatnonzero(seen)
        if given.size:
            gain = np.linalg.solve(cov_r[np.ix_(given, given)], cov_r[np.ix_(given, coords)]).T
            offsets = frames[:, given] - frames[:, at_reference[given]]
            predicted = mean_r[coords] + (offsets - mean_r[given]) @ gain.T
            spread = cov_r[np.ix_(coords, coords)] - gain @ cov_r[np.ix_(given, coords)]
        else:
            predicted = np.broadcast_to(mean_r[coords], (len(rows), len(coords)))
            spread = cov_r[np.ix_(coords, coords)]
        yield rows, coords, predicted + frames[:, at_reference[coords]], spread


def _groups(labels, n_groups):
    """Indices of every label's members, label after label."""
    order = np.argsort(labels, kind="stable")
    return np.split(order, np.cumsum(np.bincount(labels, minlength=n_groups))[:-1])


def _distance_to_seen(absent, offsets):
    """Frames from every joint's frame to its nearest seen one in the sequence (inf if none)."""
    distance = np.zeros(absent.shape)
    index = np.arange(len(absent))
    for joint in range(absent.shape[1]):
        nearest = nearest_good_frame(~absent[:, joint], offsets)[2]
        distance[:, joint] = np.where(nearest >= 0, np.abs(index - nearest), np.inf)
    return distance


def _track_drift_sums(bones, lost, offsets):
    """Every joint's summed squared change per coordinate between consecutive frames that
    see it (a bone needs its parent seen too), and the count of those changes times the
    coordinates: the scale of a track fill's error one frame from the joint's last sight."""
    absent = ~np.isfinite(bones).all(axis=2) | lost[:, None]
    step = np.diff(bones, axis=0)
    both = ~absent[1:] & ~absent[:-1]
    both[offsets[1:-1] - 1] = False  # no step across two sequences
    squares = np.where(both[..., None], step, 0.0) ** 2
    return squares.sum(axis=(0, 2)), both.sum(axis=0) * bones.shape[2]


def _filled(frames, good, offsets, method):
    """``frames`` with every frame that is not ``good`` filled from its own sequence's good ones.

    Frames of a sequence without a good frame stay as they are.
    """
    previous, following, nearest = nearest_good_frame(good, offsets)
    fill = ~good & (nearest >= 0)
    repaired = frames.copy()
    if method == "hold":
        source = np.where(previous >= 0, previous, following)
        repaired[fill] = frames[source[fill]]
        return repaired
    repaired[fill] = frames[nearest[fill]]
    inside = np.flatnonzero(fill & (previous >= 0) & (following >= 0))
    if method == "linear":
        repaired[inside] = _interpolate(frames, previous[inside], following[inside], inside)
    elif method == "cubic":
        repaired[inside] = _hermite(frames, good, offsets, previous[inside], following[inside],
                                    inside)  # fmt: skip
    return repaired


def _hermite(frames, good, offsets, before, after, at):
    """Frames at ``at``, a cubic from ``before`` to ``after`` that leaves each end with the
    velocity it had there (its one-sided difference; without a good frame beyond that end,
    the gap's own slope, so a gap with neither is filled linearly)."""
    sequence = np.searchsorted(offsets, at, side="right") - 1
    first, last = offsets[sequence], offsets[sequence + 1] - 1
    shape = (-1,) + (1,) * (frames.ndim - 1)
    chord = frames[after] - frames[before]  # the slope per unit of the gap's parameter

    def end_velocity(earlier, later, usable):
        usable = (
            usable & good[np.clip(earlier, 0, None)] & good[np.clip(later, None, len(good) - 1)]
        )
        earlier, later = np.where(usable, earlier, before), np.where(usable, later, before)
        step = (frames[later] - frames[earlier]) * (after - before).reshape(shape)
        return np.where(usable.reshape(shape), step, chord)

    start_velocity = end_velocity(before - 1, before, before - 1 >= first)
    stop_velocity = end_velocity(after, after + 1, after + 1 <= last)
    s = ((at - before) / (after - before)).astype(frames.dtype).reshape(shape)
    return (
        (2 * s**3 - 3 * s**2 + 1) * frames[before]
        + (s**3 - 2 * s**2 + s) * start_velocity
        + (3 * s**2 - 2 * s**3) * frames[after]
        + (s**3 - s**2) * stop_velocity
    )


def _interpolate(frames, before, after, at):
    """Frames at positions ``at``, linear between the frames ``before`` and ``after``."""
    weight = ((at - before) / (after - before)).astype(frames.dtype)
    weight = weight.reshape((-1,) + (1,) * (frames.ndim - 1))
    return (1 - weight) * frames[before] + weight * frames[after]
