"""Velocities and accelerations appended to positions (1st and 2nd order dynamics)."""

from numbers import Integral, Real

import numpy as np
from scipy.signal import savgol_filter
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceTransformer, SkeletonMixin
from ..utils._docstrings import fill_doc
from ..utils._search_space import Categorical
from ..utils._sklearn_compat import Interval, StrOptions
from ._common import LAYOUT_CONSTRAINT, frame_feature_names

__all__ = ["DynamicsAugmenter", "sequence_derivative"]

# Derivatives of the polynomial through `width` equally spaced samples,
# evaluated at sample p: _STENCILS[(order, width)][p] are the sample weights.
_STENCILS = {
    (1, 2): np.array([[-1.0, 1.0], [-1.0, 1.0]]),
    (1, 3): np.array([[-1.5, 2.0, -0.5], [-0.5, 0.0, 0.5], [0.5, -2.0, 1.5]]),
    (2, 3): np.array([[1.0, -2.0, 1.0]] * 3),
}

# (samples in the window, how many of them precede the frame) per scheme and order.
_WINDOWS = {
    "central": {1: (3, 1), 2: (3, 1)},
    "backward": {1: (2, 1), 2: (3, 2)},
}

_PREFIXES = {0: "", 1: "v", 2: "a"}


@fill_doc
def sequence_derivative(frames, offsets, order, scheme="central"):
    """Finite-difference derivative of packed sequences, frame by frame.

    Each frame's derivative comes from a small window of samples of its own
    sequence. The window is centred (``"central"``) or ends at the frame
    (``"backward"``); near the ends of a sequence it slides inside the
    sequence, which gives one-sided differences of the same accuracy
    instead of differences across sequence boundaries.

    - ``"central"``: 3 samples for both orders; exact for polynomials of
      degree 2 (``np.gradient(..., edge_order=2)`` for order 1).
    - ``"backward"``: ``x[t] - x[t-1]`` (exact for degree 1) and
      ``x[t] - 2 x[t-1] + x[t-2]`` (exact for degree 2); causal except at
      the first frames of a sequence.

    Sequences too short for the window use the widest window that fits
    (two samples for velocity); a derivative needing more samples than the
    sequence has is 0.

    Parameters
    ----------
    %(packed_frames)s
    order : {1, 2}
        Order of the derivative, per frame step.
    scheme : {"central", "backward"}, default="central"
        Placement of the window.

    Returns
    -------
    derivative : ndarray, same shape and dtype as ``frames``

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import sequence_derivative
    >>> x = np.array([0.0, 1, 4, 9, 100, 102])[:, None]  # two sequences
    >>> sequence_derivative(x, np.array([0, 4, 6]), 1)[:, 0]
    array([0., 2., 4., 6., 2., 2.])
    """
    width_wanted, before = _WINDOWS[scheme][order]
    lengths = np.diff(offsets)
    starts = np.repeat(offsets[:-1], lengths)
    length = np.repeat(lengths, lengths)
    width = np.minimum(width_wanted, length)
    frame = np.arange(len(frames))
    derivative = np.zeros_like(frames)
    trailing = (1,) * (frames.ndim - 1)
    for w in np.unique(width):
        if (order, w) not in _STENCILS:
            continue  # too few samples: the derivative stays 0
        sel = width == w
        at = frame[sel]
        first = np.clip(at - before, starts[sel], starts[sel] + length[sel] - w)
        weights = _STENCILS[(order, w)][at - first].astype(frames.dtype)
        derivative[sel] = sum(
            weights[:, k].reshape(-1, *trailing) * frames[first + k] for k in range(w)
        )
    return derivative


def _savgol_derivative(frames, offsets, order, window_length, polyorder, scheme):
    """Savitzky-Golay smoothed derivative, sequence by sequence.

    Short sequences use the longest odd window that fits (and a lower
    polynomial degree if needed); where that degree is below ``order`` they
    fall back to the difference ``scheme``.
    """
    result = np.empty_like(frames)
    for start, stop in zip(offsets[:-1], offsets[1:]):
        length = stop - start
        window = min(window_length, length if length % 2 else length - 1)
        degree = min(polyorder, window - 1)
        if degree < order:
            result[start:stop] = sequence_derivative(
                frames[start:stop], np.array([0, length]), order, scheme
            )
        else:
            result[start:stop] = savgol_filter(
                frames[start:stop], window, degree, deriv=order, axis=0, mode="interp"
            )
    return result


def dynamics_feature_name(name, order):
    """``left_hand_x`` -> ``left_hand_vx`` (order 1), ``left_hand_ax`` (order 2)."""
    prefix = _PREFIXES[order]
    head, sep, tail = str(name).rpartition("_")
    return f"{head}{sep}{prefix}{tail}"


def dynamics_feature_names(names, orders):
    """Flat output names of frames that hold ``orders`` of ``names`` along their last axis."""
    rename = np.vectorize(dynamics_feature_name, otypes=[object])
    return np.concatenate([rename(names, order) for order in orders], axis=-1).ravel()


class DynamicsFeatureNamesMixin:
    """``get_feature_names_out`` of steps that output a pose and its derivatives.

    A subclass's ``_output_orders()`` names the derivative orders of its output
    blocks, in their order (0: the pose itself).
    """

    def get_feature_names_out(self, input_features=None):
        """Names of the output features, e.g. ``left_hand_x``, ``left_hand_vx``.

        The velocity and acceleration of ``name_q`` are ``name_vq`` and
        ``name_aq``; a name without ``_`` gets the prefix (``x0`` -> ``vx0``).

        Parameters
        ----------
        input_features : array-like of str, default=None
            Input feature names; by default from the fitted layout for skeleton
            frames, else those seen in ``fit`` or ``x0, x1, ...``.

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        names = frame_feature_names(self, input_features)
        return dynamics_feature_names(names, self._output_orders())


@fill_doc
class DynamicsAugmenter(DynamicsFeatureNamesMixin, SkeletonMixin, BaseSequenceTransformer):
    """Append velocities and accelerations to the positions of every frame.

    The thesis feeds its maps positions plus their 1st and 2nd order
    dynamics; ``orders`` chooses which of the three the output holds. The
    derivatives are finite differences within each sequence (never across
    the boundary of two sequences); near the start and end of a sequence
    the difference window slides inside it, so the first frames get
    one-sided differences of the same accuracy instead of zeros or jumps.

    Works on raw skeleton frames ``(T, J, C)`` (output ``(T, J, C * n_orders)``:
    per joint ``x, y, z, vx, vy, vz, ax, ay, az``) and on feature frames
    ``(T, F)`` (output ``(T, F * n_orders)``: all positions, then all
    velocities, then all accelerations). Either way the orders are
    concatenated along the last frame axis.

    Parameters
    ----------
    orders : sequence of {0, 1, 2}, default=(0, 1, 2)
        Which quantities to output, in this order: 0 the input itself, 1 its
        velocity, 2 its acceleration.
    scheme : {"central", "backward"}, default="central"
        Difference scheme when ``window_length`` is None (and for sequences
        too short for the smoothing window otherwise). ``"central"``:
        second-order accurate, exact for quadratic motion (the default:
        sequences are recorded before they are classified, so the future
        frame is known). ``"backward"``: the thesis's difference of
        consecutive frames, causal, exact for linear motion (velocity) and
        quadratic motion (acceleration), but half a frame late.
    window_length : int, default=None
        If given, smooth with a Savitzky-Golay filter of this (odd) window:
        every order, including the positions, is the derivative of a local
        polynomial fit (``scipy.signal.savgol_filter``, ``mode="interp"``, so
        the ends are fitted, not padded). Use it on noisy sensor data, where
        plain differences amplify the noise, most of all for accelerations.
    polyorder : int, default=2
        Degree of the Savitzky-Golay polynomials; at least the highest order
        asked for, and below ``window_length``.
    frame_rate : float, default=None
        Frames per second. If given, derivatives are per second (velocity
        times ``frame_rate``, acceleration times ``frame_rate ** 2``);
        otherwise per frame.
    layout : str or SkeletonLayout, default=None
        Only names the output features of skeleton frames that carry no
        layout; in a pipeline they carry the previous step's.

    %(frame_layout_attributes)s

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.preprocessing import DynamicsAugmenter
    >>> seq = (np.arange(5.0) ** 2)[:, None]  # x = t**2
    >>> DynamicsAugmenter().fit_transform([seq])[0]
    array([[ 0., 0., 2.],
           [ 1., 2., 2.],
           [ 4., 4., 2.],
           [ 9., 6., 2.],
           [16., 8., 2.]])
    >>> DynamicsAugmenter(orders=(1,)).fit([seq]).get_feature_names_out(["hand_x"])
    array(['hand_vx'], dtype=object)
    """

    _frame_ndim = None
    _layout_required = False
    _reads_positions = False  # differentiates any values per joint

    _parameter_constraints = {
        "orders": ["array-like"],
        "scheme": [StrOptions({"central", "backward"})],
        "window_length": [Interval(Integral, 3, None, closed="left"), None],
        "polyorder": [Interval(Integral, 0, None, closed="left")],
        "frame_rate": [Interval(Real, 0, None, closed="neither"), None],
        "layout": [*LAYOUT_CONSTRAINT, None],
    }

    def __init__(
        self,
        *,
        orders=(0, 1, 2),
        scheme="central",
        window_length=None,
        polyorder=2,
        frame_rate=None,
        layout=None,
    ):
        self.orders = orders
        self.scheme = scheme
        self.window_length = window_length
        self.polyorder = polyorder
        self.frame_rate = frame_rate
        self.layout = layout

    def _search_space(self):
        return {"orders": Categorical(((0,), (0, 1), (0, 1, 2)))}

    def _fit(self, batch, y):
        highest = max(self._checked_orders())
        if self.window_length is not None:
            if self.window_length % 2 == 0:
                raise ValueError(f"window_length must be odd, got {self.window_length}.")
            if not highest <= self.polyorder < self.window_length:
                raise ValueError(
                    f"polyorder={self.polyorder} must be at least the highest order "
                    f"({highest}) and below window_length={self.window_length}."
                )

    def _checked_orders(self):
        orders = np.atleast_1d(np.asarray(self.orders))
        if (
            orders.size == 0
            or not np.issubdtype(orders.dtype, np.integer)
            or not set(orders.tolist()) <= {0, 1, 2}
            or len(set(orders.tolist())) != orders.size
        ):
            raise ValueError(
                f"orders must be distinct values from {{0, 1, 2}}; got {self.orders!r}."
            )
        return orders.tolist()

    def look_back(self):
        """Frames at the end of a sequence that its last output frame depends on.

        The smoothing window, or the widest difference stencil of ``orders``
        (one-sided at the end: 3 frames for the central scheme).

        Returns
        -------
        n_frames : int
        """
        if self.window_length is not None:
            return self.window_length
        return max(
            _WINDOWS[self.scheme][order][0] if order else 1 for order in self._checked_orders()
        )

    def _transform(self, batch):
        frames = batch.frames
        parts = [self._quantity(frames, batch.offsets, order) for order in self._checked_orders()]
        return batch.with_frames(np.concatenate(parts, axis=-1))

    def _quantity(self, frames, offsets, order):
        if self.window_length is not None:
            quantity = _savgol_derivative(
                frames, offsets, order, self.window_length, self.polyorder, self.scheme
            )
        elif order == 0:
            return frames  # concatenated into a new array by _transform
        else:
            quantity = sequence_derivative(frames, offsets, order, self.scheme)
        if self.frame_rate is not None and order:
            quantity *= frames.dtype.type(self.frame_rate**order)
        return quantity

    def _output_orders(self):
        return self._checked_orders()
