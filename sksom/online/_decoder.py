"""Duration-aware online decoding: fixed-lag Viterbi over an explicit-duration HMM.

Each class ``c`` (the actions and the background) is a chain of ``D_c``
states: entering ``c`` means staying at least ``D_c`` frames (its shortest
plausible duration), after which it stays with probability ``stay_c`` per
frame (a geometric tail of the mean duration) or leaves to another class
``c'`` with the probability ``switch[c, c']`` of that transition. This is a
hidden semi-Markov model whose duration law is "at least ``D_c``, then
geometric", written as an ordinary HMM over ``sum(D_c)`` states, so the
Viterbi recursion costs ``O(sum D_c + n_classes^2)`` per frame. With every
``D_c = 1`` it is the plain HMM smoothing of the per-frame evidence.

The evidence of frame ``t`` for class ``c`` is ``weight * (log p(c | x_t) -
log prior_c)``, a scaled likelihood (the head's posterior divided by the
class prior); ``weight < 1`` accounts for consecutive frames' evidence not
being independent.

Online, with a fixed ``lag`` ``L``: after frame ``t`` the most likely state
sequence ending at ``t`` is traced back ``L`` frames and the state it gives
frame ``t - L`` is final; every hypothesis whose path does not pass through
that state is dropped, so the final states form one path of the model (and
keep the minimum durations). The class of the best path's last state is
what is shown at ``t`` (provisional, revised at most ``L`` frames later). The recursion runs
frame by frame in a compiled kernel whatever the number of frames fed at
once, so a stream fed frame by frame or in chunks is decoded identically.
"""

import numba
import numpy as np

__all__ = ["DurationViterbi"]


@numba.njit(cache=True)
def _viterbi_frames(evidence, first, last, log_stay, log_switch, log_start, state_class,
                    delta, ring, t0, lag, shown, decided):  # fmt: skip
    """Advance the recursion over ``evidence`` (n, n_classes); fills shown and decided."""
    n, n_classes = evidence.shape
    n_states = delta.shape[0]
    new = np.empty(n_states)
    entry = np.empty(n_classes)
    entry_from = np.empty(n_classes, dtype=np.int64)
    for i in range(n):
        t = t0 + i
        slot = t % (lag + 1)
        back = ring[slot]
        if t == 0:
            for c in range(n_classes):
                entry[c] = log_start[c]
                entry_from[c] = -1
        else:
            for c in range(n_classes):
                best, best_from = -np.inf, -1
                for p in range(n_classes):
                    score = delta[last[p]] + log_switch[p, c]
                    if score > best:
                        best, best_from = score, last[p]
                entry[c], entry_from[c] = best, best_from
        for c in range(n_classes):
            e = evidence[i, c]
            f, z = first[c], last[c]
            for s in range(f + 1, z):
                new[s] = delta[s - 1] + e if t > 0 else -np.inf
                back[s] = s - 1
            if f == z:
                # One state: entered from another class or kept.
                kept = delta[z] + log_stay[c] if t > 0 else -np.inf
                if kept >= entry[c]:
                    new[z], back[z] = kept + e, z
                else:
                    new[z], back[z] = entry[c] + e, entry_from[c]
            else:
                new[f], back[f] = entry[c] + e, entry_from[c]
                moved = delta[z - 1] if t > 0 else -np.inf
                kept = delta[z] + log_stay[c] if t > 0 else -np.inf
                if kept >= moved:
                    new[z], back[z] = kept + e, z
                else:
                    new[z], back[z] = moved + e, z - 1
        top, best_state = -np.inf, 0
        for s in range(n_states):
            if new[s] > top:
                top, best_state = new[s], s
        for s in range(n_states):
            delta[s] = new[s] - top  # keeps the scores bounded; the argmax is unchanged
        shown[i] = state_class[best_state]
        if t >= lag:
            committed = _ancestor(ring, best_state, t, lag)
            decided[i] = state_class[committed]
            # Only paths through the committed state stay: the final labels form one
            # path of the model, which keeps every class's minimum duration.
            for s in range(n_states):
                if delta[s] > -np.inf and _ancestor(ring, s, t, lag) != committed:
                    delta[s] = -np.inf
        else:
            decided[i] = -1


@numba.njit(cache=True)
def _ancestor(ring, state, t, lag):
    """State at frame ``t - lag`` of the best path to ``state`` at frame ``t``."""
    for k in range(lag):
        state = ring[(t - k) % (lag + 1)][state]
    return state


@numba.njit(cache=True)
def _trace_back(delta, ring, t, lag, state_class, n_frames):
    """Classes of the last ``n_frames`` frames (up to ``t``) on the best path."""
    s = np.argmax(delta)
    codes = np.empty(n_frames, dtype=np.int64)
    for k in range(n_frames):
        codes[n_frames - 1 - k] = state_class[s]
        if k < n_frames - 1:
            s = ring[(t - k) % (lag + 1)][s]
    return codes


class DurationViterbi:
    """State of the fixed-lag Viterbi decoding of one stream.

    Parameters
    ----------
    min_duration : ndarray of int, shape (n_classes,)
        ``D_c`` >= 1, frames of the chain of every class.
    stay : ndarray of float, shape (n_classes,)
        Probability of staying in ``c`` per frame once ``D_c`` frames are
        done, in [0, 1).
    switch : ndarray of shape (n_classes, n_classes)
        Probability of each transition between classes; rows sum to one, the
        diagonal is ignored.
    start : ndarray of shape (n_classes,)
        Probability of the class of the first frame.
    lag : int
        Frames after which a frame's class is final.
    """

    def __init__(self, min_duration, stay, switch, start, lag):
        min_duration = np.asarray(min_duration, dtype=np.int64)
        self.n_classes = len(min_duration)
        self.last = np.cumsum(min_duration) - 1
        self.first = self.last - min_duration + 1
        self.state_class = np.repeat(np.arange(self.n_classes), min_duration)
        with np.errstate(divide="ignore"):
            self.log_stay = np.log(stay)
            leave = np.asarray(switch, dtype=np.float64).copy()
            np.fill_diagonal(leave, 0.0)
            leave /= np.maximum(leave.sum(axis=1, keepdims=True), 1e-300)
            self.log_switch = np.log(leave * (1.0 - np.asarray(stay))[:, None])
            self.log_start = np.log(start)
        self.lag = int(lag)
        self.reset()

    def reset(self):
        self.n_frames = 0
        self._delta = np.zeros(len(self.state_class))
        self._ring = np.zeros((self.lag + 1, len(self.state_class)), dtype=np.int64)

    def feed(self, evidence):
        """Decode the next frames.

        Parameters
        ----------
        evidence : ndarray of shape (n, n_classes)
            Log evidence of every frame for every class.

        Returns
        -------
        shown : ndarray of int, shape (n,)
            Class shown at each frame (the end of the best path then).
        decided : ndarray of int, shape (n_decided,)
            Final classes of the frames that became final, in order (frame
            ``t - lag`` for each frame ``t >= lag``).
        """
        evidence = np.ascontiguousarray(evidence, dtype=np.float64)
        n = len(evidence)
        shown = np.empty(n, dtype=np.int64)
        decided = np.empty(n, dtype=np.int64)
        _viterbi_frames(
            evidence, self.first, self.last, self.log_stay, self.log_switch, self.log_start,
            self.state_class, self._delta, self._ring, self.n_frames, self.lag, shown, decided,
        )  # fmt: skip
        # Frames before frame lag decide nothing: they lead the chunk.
        undecided = min(n, max(0, self.lag - self.n_frames))
        self.n_frames += n
        return shown, decided[undecided:]

    def pending(self):
        """Classes of the frames not final yet (the last ``lag``), on the current best path."""
        n = min(self.lag, self.n_frames)
        if n == 0:
            return np.empty(0, dtype=np.int64)
        return _trace_back(
            self._delta, self._ring, self.n_frames - 1, self.lag, self.state_class, n
        )

    def copy_state(self):
        return self.n_frames, self._delta.copy(), self._ring.copy()

    def restore_state(self, state):
        self.n_frames, self._delta, self._ring = state[0], state[1].copy(), state[2].copy()
