"""Numba kernels of the preprocessing steps: one pass over the packed frames per step.

The steps of the default chain used to build every quantity as a numpy array
of all frames (centred poses, smoothed poses, each difference, norms, scaled
copies, then one concatenation): memory traffic, not arithmetic, set their
speed. Here every output frame is computed from its own sequence's frames
and written once; the helpers called per frame are inlined (a call that
passes arrays costs more than the frame's arithmetic). The kernels are sequential: a parallel region costs 25 µs
to 0.6 ms to start on a loaded 2-core machine, more than a step's work on
the few frames the online front end passes, and one core already runs these
steps several times faster than the map after them.

Frames are flat, ``(n, D)`` with ``D = G * C`` values per frame in groups
of ``C``: skeleton frames ``(J, C)`` joint by joint, feature frames ``(F,)``
as one group of ``F`` (the inner loops then run over contiguous values,
which the compiler vectorises). Every value is computed in the
frames' dtype (float32 or float64) with the operations in the order of the
numpy formulas they replace, so the results are theirs to rounding (the
tests compare them with those formulas).
"""

import numpy as np
from numba import njit

# Twice and four times the three-point first and second derivatives (the moving pose's
# P(t+1) - P(t-1) and P(t+2) + P(t-2) - 2 P(t) inside a sequence), per position of the
# frame in its window, and the two-point velocity of a two-frame sequence; scaling a
# difference by a power of two changes no rounding.
_VELOCITY_3 = np.array([[-3.0, 4.0, -1.0], [-1.0, 0.0, 1.0], [1.0, -4.0, 3.0]])
_ACCELERATION_3 = np.array([4.0, -8.0, 4.0])
_VELOCITY_2 = np.array([-2.0, 2.0])


def gaussian_taps(sigma, radius, dtype):
    """Weights of the shifts ``-radius .. radius`` of a Gaussian of ``sigma`` frames."""
    shifts = range(-radius, radius + 1)
    return np.array([np.exp(-0.5 * (shift / sigma) ** 2) for shift in shifts]).astype(dtype)


@njit(cache=True, nogil=True)
def centre(frames, n_coords, origin, out):
    """``frames`` (n, D) minus the mean of their ``origin`` joints (int array), into ``out``.

    One joint is a joint origin, all of them the centroid, two the midpoint of
    a pose estimator's hips.
    """
    n_groups = frames.shape[1] // n_coords
    size = frames.dtype.type(len(origin))
    origin_values = np.empty(n_coords, dtype=frames.dtype)
    for t in range(len(frames)):
        for c in range(n_coords):
            total = frames[t, origin[0] * n_coords + c]
            for k in range(1, len(origin)):
                total += frames[t, origin[k] * n_coords + c]
            origin_values[c] = total / size
        for g in range(n_groups):
            for c in range(n_coords):
                out[t, g * n_coords + c] = frames[t, g * n_coords + c] - origin_values[c]


@njit(cache=True, nogil=True)
def _smooth(values, taps, out):
    """Gaussian ``taps`` along time over one sequence ``values`` (L, D), cut at its ends
    and renormalised there."""
    n_frames, n_values = values.shape
    radius = (len(taps) - 1) // 2
    for t in range(n_frames):
        first, stop = max(0, t - radius), min(n_frames, t + radius + 1)
        weight = taps[first - t + radius]
        total = weight
        for d in range(n_values):
            out[t, d] = weight * values[first, d]
        for s in range(first + 1, stop):
            weight = taps[s - t + radius]
            total += weight
            for d in range(n_values):
                out[t, d] += weight * values[s, d]
        for d in range(n_values):
            out[t, d] /= total


@njit(cache=True, nogil=True)
def smooth_sequences(frames, offsets, taps, out):
    """:func:`_smooth` over every sequence of packed ``frames`` (n, D)."""
    for i in range(len(offsets) - 1):
        start, stop = offsets[i], offsets[i + 1]
        _smooth(frames[start:stop], taps, out[start:stop])


@njit(cache=True, inline="always")
def _differences(pose, t, velocity, acceleration):
    """Frame ``t``'s velocity and acceleration (D,) from its sequence's ``pose`` (L, D).

    The window of three frames slides inside the sequence at its ends; a
    sequence of two frames has only a velocity, one of one frame neither.
    """
    n_frames, n_values = pose.shape
    typed = pose.dtype.type
    if n_frames >= 3:
        first = min(max(t - 1, 0), n_frames - 3)
        w = t - first
        v0, v1, v2 = typed(_VELOCITY_3[w, 0]), typed(_VELOCITY_3[w, 1]), typed(_VELOCITY_3[w, 2])
        a0, a1 = typed(_ACCELERATION_3[0]), typed(_ACCELERATION_3[1])
        x0, x1, x2 = pose[first], pose[first + 1], pose[first + 2]
        for d in range(n_values):
            velocity[d] = v0 * x0[d] + v1 * x1[d] + v2 * x2[d]
            acceleration[d] = a0 * x0[d] + a1 * x1[d] + a0 * x2[d]
    elif n_frames == 2:
        w0, w1 = typed(_VELOCITY_2[0]), typed(_VELOCITY_2[1])
        for d in range(n_values):
            velocity[d] = w0 * pose[0, d] + w1 * pose[1, d]
        acceleration[:] = 0
    else:
        velocity[:] = 0
        acceleration[:] = 0


@njit(cache=True, inline="always")
def _norm(values):
    """Euclidean norm of a frame's part (D,)."""
    total = values.dtype.type(0)
    for d in range(len(values)):
        total += values[d] * values[d]
    return np.sqrt(total)


@njit(cache=True, inline="always")
def _unit_scale(norm, floor, one):
    """1 / norm, or 0 for a part whose norm is at most ``floor`` (no direction to keep)."""
    return one / norm if norm > floor else one - one


@njit(cache=True, inline="always")
def combine_frame(pose, velocity, acceleration, n_coords, alpha, beta, normalize, root_eps, out):
    """The output frame ``out`` (3D,) ``[P, alpha dP, beta d2P]`` group by group from one
    frame's parts (D,).

    With ``normalize`` every part is first scaled to unit norm; a part whose
    norm is at most ``root_eps`` times the pose's (a still pose's rounding
    errors) stays zero.
    """
    one = pose.dtype.type(1)
    pose_scale = velocity_scale = acceleration_scale = one
    if normalize:
        pose_norm = _norm(pose)
        floor = root_eps * pose_norm
        pose_scale = _unit_scale(pose_norm, floor, one)
        velocity_scale = _unit_scale(_norm(velocity), floor, one)
        acceleration_scale = _unit_scale(_norm(acceleration), floor, one)
    for g in range(len(pose) // n_coords):
        source, target = g * n_coords, 3 * g * n_coords
        for c in range(n_coords):
            out[target + c] = pose[source + c] * pose_scale
            out[target + n_coords + c] = velocity[source + c] * velocity_scale * alpha
            out[target + 2 * n_coords + c] = acceleration[source + c] * acceleration_scale * beta


@njit(cache=True, nogil=True)
def combine_frames(pose, velocity, acceleration, n_coords, alpha, beta, normalize, root_eps, out):
    """:func:`combine_frame` of every frame of the parts (n, D) into ``out`` (n, 3D)."""
    for t in range(len(pose)):
        combine_frame(
            pose[t], velocity[t], acceleration[t], n_coords, alpha, beta, normalize, root_eps,
            out[t],
        )  # fmt: skip


@njit(cache=True, nogil=True)
def moving_pose(frames, offsets, n_coords, origin, taps, alpha, beta, normalize, root_eps, out):
    """The moving pose of packed ``frames`` (n, D) into ``out`` (n, 3D).

    Per sequence: centred on the mean of the ``origin`` joints (an int array;
    empty: not centred), smoothed with ``taps`` (none: no smoothing), then
    every frame's differences and :func:`combine_frame`.
    """
    velocity = np.empty(frames.shape[1], dtype=frames.dtype)
    acceleration = np.empty_like(velocity)
    for i in range(len(offsets) - 1):
        start, stop = offsets[i], offsets[i + 1]
        pose = frames[start:stop]
        if len(origin):
            centred = np.empty_like(pose)
            centre(pose, n_coords, origin, centred)
            pose = centred
        if len(taps):
            smoothed = np.empty_like(pose)
            _smooth(pose, taps, smoothed)
            pose = smoothed
        for t in range(stop - start):
            _differences(pose, t, velocity, acceleration)
            combine_frame(
                pose[t], velocity, acceleration, n_coords, alpha, beta, normalize, root_eps,
                out[start + t],
            )  # fmt: skip


@njit(cache=True, nogil=True)
def scale_links(frames, bones, lengths, roots, out):
    """Every bone of ``frames`` (n, J, C) at its standard length, walked root to leaves.

    ``bones`` (B, 2) are ``(parent, child)`` pairs ordered root to leaves,
    ``lengths`` (B,) their standard lengths, ``roots`` the joints without a
    parent, which stay where they are. A bone of length zero stays zero.
    """
    n_coords = frames.shape[2]
    for t in range(len(frames)):
        frame, placed = frames[t], out[t]
        for j in roots:
            placed[j] = frame[j]
        for b in range(len(bones)):
            parent, child = bones[b, 0], bones[b, 1]
            total = frame.dtype.type(0)
            for c in range(n_coords):
                vector = frame[child, c] - frame[parent, c]
                total += vector * vector
            norm = np.sqrt(total)
            if norm > 0:
                stretch = lengths[b] / norm
                for c in range(n_coords):
                    vector = frame[child, c] - frame[parent, c]
                    placed[child, c] = placed[parent, c] + vector * stretch
            else:
                placed[child] = placed[parent]
