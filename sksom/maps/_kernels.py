"""Numba kernels of the self-organizing maps.

Every kernel that runs in parallel (``prange``) computes each output element
from its own inputs in a fixed order, so the results do not depend on the
number of threads; training kernels that update weights sample after sample
are sequential.

Kernels specialise on the dtype of the frames and weights (float64 or
float32, the same for both): distances and weight updates are computed in
that dtype. Sums over many frames (the batch map's per-unit sums, the summed
quantization error) are accumulated in float64 whatever the dtype, so that
their rounding does not grow with the number of frames.
"""

import threading

import numpy as np
from numba import njit, prange

from ..utils._kernels import squared_distances_to
from ..utils._threads import blocks_in_threads, thread_buffer

# Reassociation lets LLVM vectorise the feature sums; the order is fixed at
# compile time, so results stay reproducible run to run.
_FASTMATH = {"reassoc", "contract"}


@njit(cache=True, fastmath=_FASTMATH)
def _squared_distance(x, weights, unit):
    total = x.dtype.type(0.0)
    for f in range(x.shape[0]):
        diff = x[f] - weights[unit, f]
        total += diff * diff
    return total


@njit(cache=True)
def _best_unit(x, weights):
    best, best_d2 = 0, np.inf
    for unit in range(weights.shape[0]):
        d2 = _squared_distance(x, weights, unit)
        if d2 < best_d2:
            best, best_d2 = unit, d2
    return best, best_d2


@njit(cache=True)
def _count_win(x, weights, wins):
    """The unit nearest ``x`` and its distance, with one more win counted for it."""
    winner, winner_d2 = _best_unit(x, weights)
    wins[winner] += 1
    return winner, np.sqrt(winner_d2)


# Frames per block of the matching by matrix products: a block of products
# (frames × units) stays within a few MB, in cache between the product and
# the search that reads it.
_MATCH_BLOCK = 2048
# Frames per block of a map's responses to every unit (distances, activity, the
# winner search's scores): a block of a 3600-unit map's stays in a core's cache
# from the product to its last use, and blocks are computed side by side on the cores.
RESPONSE_BLOCK = 256


def nearest_units(X, weights, first, first_d2, second=None):
    """Best (and second-best) matching unit of every row of ``X``.

    Writes the winners into ``first``, their squared distances into
    ``first_d2`` and, when ``second`` is given, the runners-up into it (all
    of length ``len(X)``). Units are ranked by ``||w||² - 2 x·w``
    (``||x - w||²`` without the frame's own constant term), the products
    coming from BLAS block by block — many times faster than a distance
    loop. Those scores carry a rounding error that depends on how BLAS
    summed them (the batch, the kernel, the threads), so the units whose
    score is within :func:`score_slack` of the best are compared by their
    squared distance computed directly, which depends on the frame and the
    unit alone; equal distances go to the lower index. A row's winner is
    thus the same in any batch, and its squared distance carries no
    cancellation error.
    """
    # -2 w instead of w: BLAS gives -2 x·w directly, exactly (a power of two), and the
    # ranking takes one pass over the products fewer.
    weights_t = np.multiply(weights.T, weights.dtype.type(-2.0), order="C")
    unit_norms = np.einsum("uf,uf->u", weights, weights)
    largest_norm = _largest_norm(unit_norms)
    if second is None:
        _winners_in_threads(X, weights, weights_t, unit_norms, largest_norm, first, first_d2)
        return
    scores = np.empty((min(_MATCH_BLOCK, X.shape[0]), weights.shape[0]), dtype=X.dtype)
    for start in range(0, X.shape[0], _MATCH_BLOCK):
        rows = slice(start, start + _MATCH_BLOCK)
        block = X[rows]
        block_scores = scores[: block.shape[0]]
        np.matmul(block, weights_t, out=block_scores)
        block_scores += unit_norms
        slack = score_slack(block, largest_norm)
        _two_best(block, weights, block_scores, slack, first[rows], first_d2[rows], second[rows])


def _largest_norm(unit_norms):
    return float(np.sqrt(unit_norms.max())) if unit_norms.size else 0.0


def score_slack(X, largest_norm):
    """Per row of ``X``, a bound on the rounding of the difference of two units' scores.

    A score ``||w||² - 2 x·w`` sums ``F`` products (in any order: BLAS's
    blocking, kernel and threads choose it) and adds a norm, itself a sum of
    ``F`` products; by the standard bound of a floating-point dot product its
    error is at most ``γ (2 ||x|| ||w|| + ||w||²)`` with ``γ = (F + 1) u``
    (``u`` the unit roundoff, half the machine epsilon). Two scores differ from
    their exact difference by at most twice that; the slack doubles it again,
    with ``||w||`` the largest unit norm, so that it covers the terms of order
    ``u²`` and the rounding of the slack itself.
    """
    eps = np.finfo(X.dtype).eps  # = 2 u
    frame_norms = np.sqrt(np.einsum("nf,nf->n", X, X, dtype=np.float64))
    gamma = 2.0 * (X.shape[1] + 1) * eps
    return gamma * (2.0 * frame_norms * largest_norm + largest_norm**2)


def _winners_in_threads(X, weights, weights_t, unit_norms, largest_norm, first, first_d2):
    """The winner alone (training), blocks side by side on the cores."""
    store = threading.local()

    def match(rows):
        block = X[rows]
        scores = thread_buffer(store, block.shape[0], weights.shape[0], X.dtype)
        np.matmul(block, weights_t, out=scores)
        scores += unit_norms
        winners_of_scores(block, weights, scores, score_slack(block, largest_norm),
                          first[rows], first_d2[rows])  # fmt: skip

    for _ in blocks_in_threads(match, X.shape[0], RESPONSE_BLOCK):
        pass


def winners_of_scores(X, weights, scores, slack, first, first_d2):
    """The winner of every row of ``scores`` (``||w||² - 2 x·w`` up to rounding), tie-safe.

    ``slack`` bounds, per row, the rounding of the difference of two scores
    (:func:`score_slack`). numpy's vectorised ``argmin`` finds the best score;
    a vectorised count tells the rows where another unit is within ``slack``
    of it — a tie to rounding —, and only on those rows are the candidates
    compared by the squared distance computed directly (lower index first
    among equal distances). Writes ``first`` and ``first_d2``; runs without
    the GIL but for the ``argmin``.
    """
    best = np.argmin(scores, axis=1)
    limits = scores[np.arange(scores.shape[0]), best] + slack.astype(scores.dtype)
    _settle_ties(X, weights, scores, limits, best, first, first_d2)


@njit(cache=True, nogil=True)
def _settle_ties(X, weights, scores, limits, best, first, first_d2):
    for i in range(X.shape[0]):
        limit = limits[i]
        n_candidates = 0
        for unit in range(scores.shape[1]):
            n_candidates += scores[i, unit] <= limit
        winner, winner_d2 = best[i], _squared_distance(X[i], weights, best[i])
        if n_candidates > 1:
            winner, winner_d2 = -1, np.inf
            for unit in range(scores.shape[1]):
                if scores[i, unit] <= limit:
                    d2 = _squared_distance(X[i], weights, unit)
                    if d2 < winner_d2:
                        winner, winner_d2 = unit, d2
        first[i] = winner
        first_d2[i] = winner_d2


@njit(cache=True, parallel=True)
def _two_best(X, weights, scores, slack, first, first_d2, second):
    """The two nearest units per row, see nearest_units.

    The two smallest ``scores`` are found first; every unit within ``slack``
    of the second of them may be one of the two nearest (rounding), and
    those are ranked by the squared distance computed directly, the lower
    index first among equal distances.
    """
    n_units = weights.shape[0]
    for i in prange(X.shape[0]):
        best_score, runner_score = np.inf, np.inf
        for unit in range(n_units):
            score = scores[i, unit]
            if score < runner_score:
                if score < best_score:
                    runner_score, best_score = best_score, score
                else:
                    runner_score = score
        limit = (runner_score if n_units > 1 else best_score) + slack[i]
        best, runner = 0, 0
        best_d2, runner_d2 = np.inf, np.inf
        for unit in range(n_units):
            if scores[i, unit] > limit:
                continue
            d2 = _squared_distance(X[i], weights, unit)
            if d2 < runner_d2:
                if d2 < best_d2:
                    runner, runner_d2 = best, best_d2
                    best, best_d2 = unit, d2
                else:
                    runner, runner_d2 = unit, d2
        first[i] = best
        first_d2[i] = best_d2
        second[i] = runner if n_units > 1 else best


def distances_by_products(X, weights_t, unit_norms, out):
    """``out[i, u] = ||X[i] - w_u||`` from BLAS's products ``X @ weights_t``.

    ``sqrt(||x||² - 2 x·w + ||w||²)``, the square floored at 0 against
    cancellation: the distances of :func:`squared_distances` up to rounding
    relative to the norms, many times faster for many frames. ``unit_norms``
    are the squared norms of the units (columns of ``weights_t``). It runs
    on the calling thread without the GIL, so that threads can compute
    blocks side by side.
    """
    np.matmul(X, weights_t, out=out)
    _distances_from_products(out, np.einsum("nf,nf->n", X, X), unit_norms, True)


@njit(cache=True, nogil=True)
def _distances_from_products(products, frame_norms, unit_norms, euclidean):
    """``products[i, u] <- ||x_i||² + ||w_u||² - 2 x_i·w_u`` floored at 0, with
    ``euclidean`` its root, in place."""
    two = products.dtype.type(2.0)
    zero = products.dtype.type(0.0)
    for i in range(products.shape[0]):
        for unit in range(products.shape[1]):
            d2 = max(frame_norms[i] + unit_norms[unit] - two * products[i, unit], zero)
            products[i, unit] = np.sqrt(d2) if euclidean else d2


def activity_exponents_by_products(X, weights_t, unit_norms, out, euclidean, normalize, factor):
    """``out[i, u] = factor * (s[i, u] - min_u s[i, u])``, ``s`` the distances to the units.

    The exponents of a map's activity ``exp(out)`` from BLAS's products:
    one pass completes the squares (and takes the root), numpy's vectorised
    row minimum follows (a minimum in a numba loop is not vectorised: ten
    times slower), and one pass subtracts and scales. ``s`` is the squared
    distance, or with ``euclidean`` the distance; without ``normalize`` the
    minimum is not subtracted. Like :func:`distances_by_products` it runs on
    the calling thread without the GIL.
    """
    np.matmul(X, weights_t, out=out)
    _distances_from_products(out, np.einsum("nf,nf->n", X, X), unit_norms, euclidean)
    low = out.min(axis=1) if normalize else np.zeros(out.shape[0], dtype=out.dtype)
    _shift_and_scale(out, low, out.dtype.type(factor))


@njit(cache=True, nogil=True)
def _shift_and_scale(values, low, factor):
    """``values[i, u] <- (values[i, u] - low[i]) * factor``, in place."""
    for i in range(values.shape[0]):
        for unit in range(values.shape[1]):
            values[i, unit] = (values[i, unit] - low[i]) * factor


@njit(cache=True, parallel=True)
def squared_distances(X, weights_t, out):
    """Squared Euclidean distances ``out[i, u] = ||X[i] - w_u||²``.

    The weights come feature-major, ``(F, U)`` (``weights.T``, contiguous): a
    caller that matches many small batches against one map transposes once.
    """
    for i in prange(X.shape[0]):
        squared_distances_to(X[i], weights_t, out[i])


@njit(cache=True)
def train_online_epoch(
    weights, coords, n_columns, row_step, X, order, alphas, sigmas, truncate, wins
):
    """Online Kohonen updates, one per entry of ``order``, in place.

    Sample ``X[order[t]]`` pulls every unit within ``truncate * sigmas[t]`` of
    its winner on the grid towards it by ``alphas[t] * G``, with
    ``G = exp(-d² / (2 sigma²))`` on grid distance ``d``. Units are stored
    row-major on a grid with ``n_columns`` columns whose rows are ``row_step``
    apart in ``coords`` and whose rows of equal parity share their column
    coordinates (rectangular and hexagonal grids). Adds one to ``wins[u]``
    for every win of unit ``u`` (a growing grid's counters) and returns the
    sum of the winners' distances at the moment they won (the running
    quantization error, times ``len(order)``).
    """
    n_units, n_features = weights.shape
    n_rows = n_units // n_columns
    # G factorises into a row and a column term: 2 (rows + columns) exps per
    # update instead of one per unit.
    row_gauss, row_d2 = np.empty(n_rows), np.empty(n_rows)
    column_gauss, column_d2 = np.empty((2, n_columns)), np.empty((2, n_columns))
    n_parities = min(2, n_rows)
    error_sum = 0.0
    for t in range(order.shape[0]):
        x = X[order[t]]
        winner, distance = _count_win(x, weights, wins)
        error_sum += distance
        alpha, sigma = alphas[t], sigmas[t]
        radius2 = (truncate * sigma) ** 2
        scale = -1.0 / (2.0 * sigma * sigma)
        row0, col0 = winner // n_columns, winner % n_columns
        reach_rows = int(truncate * sigma / row_step) + 1
        reach_cols = int(truncate * sigma) + 1
        row_lo, row_hi = max(0, row0 - reach_rows), min(n_rows, row0 + reach_rows + 1)
        col_lo, col_hi = max(0, col0 - reach_cols), min(n_columns, col0 + reach_cols + 1)
        for row in range(row_lo, row_hi):
            dy = coords[row * n_columns, 0] - coords[winner, 0]
            row_d2[row] = dy * dy
            row_gauss[row] = np.exp(dy * dy * scale)
        for parity in range(n_parities):
            for col in range(col_lo, col_hi):
                dx = coords[parity * n_columns + col, 1] - coords[winner, 1]
                column_d2[parity, col] = dx * dx
                column_gauss[parity, col] = np.exp(dx * dx * scale)
        for row in range(row_lo, row_hi):
            parity = row % 2
            for col in range(col_lo, col_hi):
                if row_d2[row] + column_d2[parity, col] > radius2:
                    continue
                rate = weights.dtype.type(alpha * row_gauss[row] * column_gauss[parity, col])
                unit = row * n_columns + col
                for f in range(n_features):
                    weights[unit, f] += rate * (x[f] - weights[unit, f])
    return error_sum


@njit(cache=True)
def sum_by_unit(X, units, n_units):
    """Per-unit sums of the rows of ``X`` and their counts (sequential, so exact order)."""
    sums = np.zeros((n_units, X.shape[1]))
    counts = np.zeros(n_units)
    add_by_unit(X, units, sums, counts)
    return sums, counts


@njit(cache=True)
def add_by_unit(X, units, sums, counts):
    """Add the rows of ``X`` to ``sums[units]`` and one to ``counts[units]``, in place.

    Sequential in row order, so that chunk after chunk gives the same float64
    sums as one call on all rows.
    """
    for i in range(X.shape[0]):
        unit = units[i]
        counts[unit] += 1.0
        for f in range(X.shape[1]):
            sums[unit, f] += X[i, f]


@njit(cache=True, parallel=True)
def neighborhood_means(coords, sums, counts, sigma, truncate, weights):
    """Kohonen's batch step: each unit becomes the neighbourhood-weighted mean.

    ``weights[u] = Σ_v G(u, v) sums[v] / Σ_v G(u, v) counts[v]``; a unit whose
    neighbourhood holds no sample keeps its weights.
    """
    n_units, n_features = sums.shape
    radius2 = (truncate * sigma) ** 2
    inv_two_sigma2 = 1.0 / (2.0 * sigma * sigma)
    for u in prange(n_units):
        numerator = np.zeros(n_features)
        denominator = 0.0
        for v in range(n_units):
            if counts[v] == 0.0:
                continue
            dy = coords[u, 0] - coords[v, 0]
            dx = coords[u, 1] - coords[v, 1]
            d2 = dy * dy + dx * dx
            if d2 > radius2:
                continue
            g = np.exp(-d2 * inv_two_sigma2)
            denominator += g * counts[v]
            for f in range(n_features):
                numerator[f] += g * sums[v, f]
        if denominator > 0.0:
            for f in range(n_features):
                weights[u, f] = numerator[f] / denominator


def rectangular_neighborhood_means(n_rows, n_columns, sums, counts, sigma, truncate, weights):
    """:func:`neighborhood_means` on a rectangular grid, in two one-dimensional passes.

    The same weighted means to rounding: the Gaussian of the grid distance is
    a product of a row and a column Gaussian, so the neighbourhood sums are a
    pass along the columns and one along the rows — about
    ``(n_rows + n_columns)`` terms per unit instead of ``n_rows * n_columns``.
    The disc of the truncation (``d <= truncate * sigma``) is kept exactly:
    each row offset ``dy`` reaches the columns ``|dx| <= w(dy)``.
    """
    n_features = sums.shape[1]
    # The counts ride along as one more feature: one pass gives both sums.
    stats = np.empty((n_rows, n_columns, n_features + 1))
    stats[..., :n_features] = sums.reshape(n_rows, n_columns, n_features)
    stats[..., n_features] = counts.reshape(n_rows, n_columns)
    widths = _disc_half_widths((truncate * sigma) ** 2, n_rows, n_columns)
    offsets = np.arange(max(n_rows, n_columns), dtype=np.float64)
    gauss = np.exp(-(offsets**2) / (2.0 * sigma * sigma))
    smoothed = _disc_sums(stats, widths, gauss).reshape(n_rows * n_columns, n_features + 1)
    denominator = smoothed[:, n_features]
    reached = denominator > 0.0
    weights[reached] = smoothed[reached, :n_features] / denominator[reached, np.newaxis]


def _disc_half_widths(radius2, n_rows, n_columns):
    """Per row offset ``dy`` in reach, the largest column offset with ``dy² + dx² <= radius2``.

    Integer offsets compared in float64 as :func:`neighborhood_means` compares
    them, capped at the grid; only offsets with ``dy² <= radius2`` are listed.
    """
    widths = []
    for dy in range(n_rows):
        if dy * dy > radius2:
            break
        dx = 0
        while dx + 1 < n_columns and dy * dy + (dx + 1) * (dx + 1) <= radius2:
            dx += 1
        widths.append(dx)
    return np.array(widths, dtype=np.int64)


@njit(cache=True)
def _disc_sums(stats, widths, gauss):
    """``out[i, j] = Σ g(dy) g(dx) stats[i + dy, j + dx]`` over ``|dx| <= widths[|dy|]``.

    Row offsets are taken from the farthest (the narrowest reach) in: the
    column sums ``columns`` widen step by step to each offset's reach, and
    every offset adds them, shifted by ``±dy`` rows, to the output.
    Sequential: a few hundred short passes, each too short to share between
    threads — parallel versions were several times slower on the shared
    2-core machine, where a descheduled thread holds up every pass.
    """
    n_rows, n_columns, n_stats = stats.shape
    columns = stats * gauss[0]
    out = np.zeros_like(stats)
    width = 0
    for dy in range(widths.shape[0] - 1, -1, -1):
        while width < widths[dy]:
            width += 1
            g = gauss[width]
            for i in range(n_rows):
                for j in range(width, n_columns):
                    for k in range(n_stats):
                        columns[i, j, k] += g * stats[i, j - width, k]
                for j in range(n_columns - width):
                    for k in range(n_stats):
                        columns[i, j, k] += g * stats[i, j + width, k]
        g = gauss[dy]
        for i in range(n_rows - dy):
            for j in range(n_columns):
                for k in range(n_stats):
                    out[i, j, k] += g * columns[i + dy, j, k]
        if dy > 0:
            for i in range(dy, n_rows):
                for j in range(n_columns):
                    for k in range(n_stats):
                        out[i, j, k] += g * columns[i - dy, j, k]
    return out
