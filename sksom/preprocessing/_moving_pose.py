"""The moving pose descriptor: a smoothed pose with its velocity and acceleration."""

import math
from numbers import Integral, Real

import numpy as np
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceTransformer, SkeletonMixin
from ..utils import offsets_from_lengths
from ..utils._docstrings import fill_doc
from ..utils._search_space import Float
from ..utils._sequences import last_frames, window_rows
from ..utils._sklearn_compat import Interval
from ._common import LAYOUT_CONSTRAINT, joint_or_midpoint
from ._dynamics import DynamicsFeatureNamesMixin
from ._kernels import (
    centre,
    combine_frames,
    gaussian_taps,
    moving_pose,
    smooth_sequences,
)

__all__ = ["MovingPoseDescriptor", "gaussian_smooth_sequences"]

# Frames of the differences at the end of a sequence (3-point one-sided stencils).
_DIFFERENCE_FRAMES = 3


@fill_doc
def gaussian_smooth_sequences(frames, offsets, sigma, radius):
    """Gaussian smoothing along time, within each sequence.

    Every frame becomes the Gaussian-weighted mean of the frames at most
    ``radius`` steps away *in its own sequence*; near the ends of a sequence
    the kernel is cut at the boundary and renormalised, so no frame is
    mixed with the next sequence or with padding.

    Parameters
    ----------
    %(packed_frames)s
    sigma : float
        Standard deviation of the kernel, in frames.
    radius : int
        Half-width of the kernel, in frames.

    Returns
    -------
    smoothed : ndarray, same shape and dtype as ``frames``

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import gaussian_smooth_sequences
    >>> x = np.array([0.0, 0, 3, 0, 0, 5, 5])[:, None]  # two sequences: 5 and 2 frames
    >>> gaussian_smooth_sequences(x, np.array([0, 5, 7]), 1.0, 1)[:, 0].round(3)
    array([0.   , 0.822, 1.356, 0.822, 0.   , 5.   , 5.   ])
    """
    frames = np.asarray(frames)
    flat, _ = _flat(frames if frames.dtype in _FLOATS else frames.astype(np.float64))
    smoothed = np.empty_like(flat)
    taps = gaussian_taps(sigma, radius, flat.dtype)
    smooth_sequences(flat, np.asarray(offsets, dtype=np.int64), taps, smoothed)
    return smoothed.reshape(frames.shape)


_FLOATS = (np.float32, np.float64)

_NO_ORIGIN = np.empty(0, dtype=np.int64)  # the kernels' origin of frames left as they are


def _flat(frames):
    """Frames ``(n, ..., C)`` as the kernels take them: ``(n, D)`` C-contiguous, and ``C``.

    Skeleton frames ``(J, C)`` are their joints' ``C`` values one after
    another; feature frames ``(F,)`` one group of ``F`` values.
    """
    n_values = math.prod(frames.shape[1:])  # not np.prod: a stream's frame pays it five times
    n_coords = frames.shape[-1] if frames.ndim > 1 else 1
    return np.ascontiguousarray(frames).reshape(len(frames), n_values), n_coords


def _side_by_side(flat_out, frames):
    """The kernels' output ``(n, 3D)`` in the shape of ``frames`` with 3 × their last axis."""
    return flat_out.reshape(*frames.shape[:-1], 3 * frames.shape[-1])


@fill_doc
class MovingPoseDescriptor(DynamicsFeatureNamesMixin, SkeletonMixin, BaseSequenceTransformer):
    """The moving pose of Zanfir, Leordeanu and Sminchisescu (ICCV 2013).

    Each frame becomes ``[P, alpha * dP, beta * d2P]``: the pose ``P``
    (centred on an origin joint, then smoothed along time with a Gaussian
    of ``sigma`` frames cut at ``radius`` frames), and its temporal
    differences over a five-frame window, ``dP(t) = P(t+1) - P(t-1)`` and
    ``d2P(t) = P(t+2) + P(t-2) - 2 P(t)``. With ``normalize=True`` each of
    ``P``, ``dP`` and ``d2P`` is first scaled to unit norm in every frame, so
    that ``alpha`` and ``beta`` weigh the three parts against each other
    whatever the units and the frame rate (without it, velocities per frame
    are small beside positions and the weights mean little). The differences are computed as
    twice and four times the central first and second derivatives of
    :func:`sequence_derivative` (one frame step): the same quantities for
    smooth motion, exact for quadratic motion, and one-sided inside the
    sequence at its ends instead of reaching past them. The paper's other
    normalisation, limb lengths of a standard skeleton, is the
    :class:`LinkScaler` placed before this step.

    Parameters
    ----------
    alpha : float, default=0.75
        Weight of the velocity part.
    beta : float, default=0.6
        Weight of the acceleration part.
    sigma : float or None, default=1.0
        Standard deviation of the temporal Gaussian, in frames; ``None`` for
        no smoothing.
    radius : int or None, default=None
        Half-width of the temporal Gaussian; ``None`` for two ``sigma``,
        rounded (at least 1): 2 at the default ``sigma``, the paper's 5-frame
        window, and a window that widens with ``sigma`` when it is tuned.
    normalize : bool, default=True
        Scale the pose, its velocity and its acceleration to unit norm in
        every frame before weighting them (a part that is zero stays zero).
    origin : str, int, "centroid" or None, default="auto"
        For skeleton frames ``(J, C)``: the joint (name, role or index)
        subtracted from every joint of a frame, ``"centroid"`` for the mean
        of the frame's joints, ``None`` to keep the coordinates. ``"auto"``
        uses the layout's ``origin`` role (the hip centre; the midpoint of the
        hips on a pose estimator's layout) if it has one and the centroid
        otherwise, so layouts without roles work unchanged. Feature frames
        ``(F,)`` are never centred.
    layout : str or SkeletonLayout, default=None
        Layout of skeleton frames that carry none (in a pipeline they carry
        the previous step's): resolves ``origin`` and names the output
        features. Without any: joints by index (``origin`` a joint index,
        ``"centroid"`` or ``None``; ``"auto"`` is the centroid).

    %(frame_layout_attributes)s
    origin_ : int, tuple of int, "centroid" or None
        The resolved origin of skeleton frames: a joint, the joints whose
        midpoint it is (a role such as COCO's hip centre), the centroid, or
        none.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import MovingPoseDescriptor
    >>> seq = (np.arange(6.0) ** 2)[:, None]  # x = t**2, feature frames
    >>> mp = MovingPoseDescriptor(sigma=None, normalize=False, alpha=1.0, beta=1.0).fit([seq])
    >>> mp.transform([seq])[0][2:4]  # x, x(t+1) - x(t-1), x(t+2) + x(t-2) - 2 x(t)
    array([[ 4.,  8.,  8.],
           [ 9., 12.,  8.]])
    >>> mp.get_feature_names_out(["hand_x"]).tolist()
    ['hand_x', 'hand_vx', 'hand_ax']
    """

    _frame_ndim = None
    _layout_required = False
    _reads_positions = False  # differentiates any values per joint

    _parameter_constraints = {
        "alpha": [Interval(Real, 0, None, closed="left")],
        "beta": [Interval(Real, 0, None, closed="left")],
        "sigma": [Interval(Real, 0, None, closed="neither"), None],
        "radius": [Interval(Integral, 1, None, closed="left"), None],
        "normalize": ["boolean"],
        "origin": [str, Integral, None],
        "layout": [*LAYOUT_CONSTRAINT, None],
    }

    def __init__(
        self, *, alpha=0.75, beta=0.6, sigma=1.0, radius=None, normalize=True, origin="auto",
        layout=None,
    ):  # fmt: skip
        self.alpha = alpha
        self.beta = beta
        self.sigma = sigma
        self.radius = radius
        self.normalize = normalize
        self.origin = origin
        self.layout = layout

    # fit resolves the origin from the layout and the frames' shape only: a
    # SequencePipeline may fit it on a chunk of the training sequences.
    _fit_reads_frames = False

    def _fit(self, batch, y):
        self.origin_ = (
            self._resolve_origin(batch.layout, batch.frame_shape)
            if len(batch.frame_shape) == 2
            else None
        )

    def _resolve_origin(self, layout, frame_shape):
        if self.origin is None or self.origin == "centroid":
            return self.origin
        if self.origin == "auto":
            has_origin = layout is not None and layout.has_role("origin")
            return joint_or_midpoint(layout, "origin") if has_origin else "centroid"
        if layout is not None:
            return joint_or_midpoint(layout, self.origin)
        if isinstance(self.origin, str):
            raise ValueError(
                f"origin={self.origin!r} names a joint; pass the layout that has it, or a "
                "joint index, 'centroid' or None."
            )
        if not -frame_shape[0] <= self.origin < frame_shape[0]:
            raise ValueError(f"origin={self.origin} is out of range for {frame_shape[0]} joints.")
        return int(self.origin) % frame_shape[0]

    def look_back(self):
        """Frames at the end of a sequence that its last output frame depends on.

        The one-sided differences at the last frame use the last three
        smoothed poses, each smoothed over ``radius`` frames before it.

        Returns
        -------
        n_frames : int
        """
        return _DIFFERENCE_FRAMES + (self._radius() if self.sigma is not None else 0)

    def _radius(self):
        """The Gaussian's half-width: ``radius``, or two ``sigma`` rounded (at least 1)."""
        return max(1, round(2 * self.sigma)) if self.radius is None else self.radius

    def _search_space(self):
        # The descriptor's time span, in frames: recordings differ in frame rate and in how
        # finely the tracker samples motion (benchmarks/time_scale.py).
        return {"sigma": Float(0.5, 6.0, log=True)}

    def _transform(self, batch):
        flat, n_coords = _flat(batch.frames)
        out = self._kernel_frames(
            flat, batch.offsets, n_coords, self._origin_code(), self.normalize, self.alpha,
            self.beta,
        )  # fmt: skip
        return batch.with_frames(_side_by_side(out, batch.frames))

    def _origin_code(self):
        """The joints whose mean is the origin, as the kernels take them (none: not centred)."""
        if self.origin_ is None:
            return _NO_ORIGIN
        if isinstance(self.origin_, str):  # "centroid"
            return np.arange(self.frame_shape_in_[0], dtype=np.int64)
        return np.atleast_1d(np.asarray(self.origin_, dtype=np.int64))

    def _kernel_frames(self, flat, offsets, n_coords, origin, normalize, alpha, beta):
        """:func:`~sksom.preprocessing._kernels.moving_pose` of flat frames ``(n, D)``."""
        dtype = flat.dtype.type
        taps = (
            np.empty(0, dtype) if self.sigma is None
            else gaussian_taps(self.sigma, self._radius(), dtype)
        )  # fmt: skip
        out = np.empty((len(flat), 3 * flat.shape[1]), dtype=dtype)
        moving_pose(
            flat, offsets, n_coords, origin, taps, dtype(alpha), dtype(beta), normalize,
            _root_eps(dtype), out,
        )  # fmt: skip
        return out

    def _linear_parts(self, frames, offsets):
        """Feature frames' smoothed pose and twice and four times its derivatives."""
        n_values = frames.shape[1]
        out = self._kernel_frames(frames, offsets, n_values, _NO_ORIGIN, False, 1.0, 1.0)
        return [out[:, k * n_values : (k + 1) * n_values] for k in range(3)]

    def _combined(self, parts):
        """The output frames from the linear parts: normalised, weighted, side by side."""
        flat = [_flat(part)[0] for part in parts]
        dtype = flat[0].dtype.type
        out = np.empty((len(flat[0]), 3 * flat[0].shape[1]), dtype=dtype)
        combine_frames(
            *flat, _flat(parts[0])[1], dtype(self.alpha), dtype(self.beta), self.normalize,
            _root_eps(dtype), out,
        )  # fmt: skip
        return _side_by_side(out, parts[0])

    def prepared(self):
        """This fitted step for many short windows: their last frames as weighted sums.

        The smoothing and the differences are linear in the centred frames,
        so the last ``n_frames`` of their output on a window of ``n_frames +
        look_back() - 1`` frames are fixed weighted sums of its frames. The
        prepared step computes the weights once (the same smoothing and
        differences applied to the unit vectors), and a window that long costs
        a few sums instead of the smoothing and differences of every frame;
        shorter windows (a stream's first frames) run through
        :meth:`transform_last`.

        Returns
        -------
        prepared : object with ``look_back`` and ``transform_last``
        """
        check_is_fitted(self)
        return _PreparedMovingPose(self)

    def _centred(self, frames):
        origin = self._origin_code()
        if not len(origin):
            return frames
        flat, n_coords = _flat(frames)
        centred = np.empty_like(flat)
        centre(flat, n_coords, origin, centred)
        return centred.reshape(frames.shape)

    def _output_orders(self):
        # The pose, its velocity and its acceleration, as _transform concatenates them.
        return (0, 1, 2)


def _root_eps(dtype):
    """Norm, relative to the pose's, at or below which a difference is rounding, not motion.

    Differences of a still pose are rounding errors, not a direction: they
    stay zero instead of being blown up to unit length.
    """
    return np.sqrt(np.finfo(dtype).eps)


class _PreparedMovingPose:
    """A fitted moving pose's last frames of full windows as weighted sums of their frames."""

    def __init__(self, step):
        self.step = step
        self._weights = {}

    def look_back(self):
        return self.step.look_back()

    def transform_last(self, batch, n_frames=1):
        window = n_frames + self.look_back() - 1
        batch = last_frames(batch, window)
        lengths = batch.lengths
        if lengths.min(initial=window) == window:  # all windows full, as online after a start
            tail = self._full_windows(batch.frames, n_frames)
            return batch.with_frames(tail, np.arange(len(lengths) + 1) * n_frames)
        full = lengths == window
        if not full.any():
            return self.step.transform_last(batch, n_frames)
        out_lengths = np.minimum(lengths, n_frames)
        out_offsets = offsets_from_lengths(out_lengths)
        tail = self._full_windows(
            batch.frames[window_rows(batch.offsets[:-1][full], lengths[full])], n_frames
        )
        short = ~full
        rows = window_rows(batch.offsets[:-1][short], lengths[short])
        start = batch.with_frames(batch.frames[rows], offsets_from_lengths(lengths[short]))
        out = np.empty((out_offsets[-1], *tail.shape[1:]), dtype=tail.dtype)
        out[window_rows(out_offsets[:-1][full], out_lengths[full])] = tail
        beginning = self.step.transform_last(start, n_frames).frames
        out[window_rows(out_offsets[:-1][short], out_lengths[short])] = beginning
        return batch.with_frames(out, out_offsets)

    def _full_windows(self, frames, n_frames):
        """The last ``n_frames`` output frames of consecutive windows of ``window`` frames."""
        weights = self._tail_weights(n_frames).astype(frames.dtype, copy=False)
        window = weights.shape[2]
        values = self.step._centred(frames).reshape(len(frames) // window, window, -1)
        # One weighted frame at a time: every output value is the same sum in the same
        # order whatever the number of windows, so a stream gives the same values frame
        # by frame and in chunks.
        total = 0
        for k in range(window):
            total = total + weights[:, None, :, k, None] * values[None, :, None, k, :]
        parts = [part.reshape(-1, *frames.shape[1:]) for part in total]
        return self.step._combined(parts)

    def _tail_weights(self, n_frames):
        """Weights ``(3, n_frames, window)`` of the window's frames in each linear part."""
        if n_frames not in self._weights:
            window = n_frames + self.look_back() - 1
            parts = self.step._linear_parts(np.eye(window), np.array([0, window]))
            self._weights[n_frames] = np.stack([part[-n_frames:] for part in parts])
        return self._weights[n_frames]
