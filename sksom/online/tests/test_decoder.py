"""The duration-aware fixed-lag decoder: minimum durations, chunking, the Viterbi path."""

import numpy as np

from sksom.online._decoder import DurationViterbi


def _viterbi(lag):
    # Class 0 lasts at least 4 frames, class 1 at least 2.
    return DurationViterbi([4, 2], [0.8, 0.8], [[0, 1], [1, 0]], [0.5, 0.5], lag)


def _decode(decoder, evidence):
    decoder.reset()
    _, decided = decoder.feed(evidence)
    return np.concatenate([decided, decoder.pending()])


def test_decoder_keeps_minimum_durations_and_chunks():
    rng = np.random.default_rng(0)
    evidence = np.log(rng.dirichlet([0.5, 0.5], size=200))
    for lag in (0, 3, 15):
        decoder = _viterbi(lag)
        codes = _decode(decoder, evidence)
        starts = np.flatnonzero(np.diff(codes)) + 1
        runs = np.diff(np.concatenate([[0], starts, [len(codes)]]))
        run_codes = codes[np.concatenate([[0], starts])]
        minimum = np.array([4, 2])[run_codes[:-1]]
        assert np.all(runs[:-1] >= minimum)  # the last run may still be growing
        decoder.reset()
        shown_whole, decided_whole = decoder.feed(evidence)
        decoder.reset()
        parts = [decoder.feed(part) for part in np.array_split(evidence, [1, 7, 50, 51, 120])]
        np.testing.assert_array_equal(np.concatenate([p[0] for p in parts]), shown_whole)
        np.testing.assert_array_equal(np.concatenate([p[1] for p in parts]), decided_whole)


def test_decoder_with_a_long_lag_is_the_viterbi_path():
    """Lag as long as the input: one path, the best one (checked by brute force)."""
    rng = np.random.default_rng(1)
    evidence = np.log(rng.dirichlet([1, 1], size=9))
    decoder = _viterbi(lag=9)
    codes = _decode(decoder, evidence)
    best, best_score = None, -np.inf
    for bits in range(2**9):
        path = np.array([(bits >> k) & 1 for k in range(9)])
        score = _path_score(path, evidence)
        if score > best_score:
            best, best_score = path, score
    np.testing.assert_array_equal(codes, best)


def _path_score(path, evidence):
    """Log probability of a class path under the model of ``_viterbi`` (-inf if invalid)."""
    minimum, stay = np.array([4, 2]), 0.8
    score = np.log(0.5) + evidence[0, path[0]]
    run = 1
    for t in range(1, len(path)):
        if path[t] == path[t - 1]:
            score += 0.0 if run < minimum[path[t]] else np.log(stay)
            run += 1
        else:
            if run < minimum[path[t - 1]]:
                return -np.inf
            score += np.log(1 - stay)
            run = 1
        score += evidence[t, path[t]]
    return score
