"""Exact nearest-frame search: float32 screening, float64 ranking.

A brute-force search is bounded by the memory traffic of the reference
frames. The screening reads them in float32 (half the traffic of float64):
a query's float32 distances to all of them pick the candidates, the frames
within a rounding-error bound of the ``n_neighbors``-th nearest, and only
those are ranked by their float64 distances, ties by reference frame. So the
neighbours are those of a float64 search of all frames, whatever the block a
query is searched in.
"""

import numpy as np

__all__ = ["FrameIndex", "nearest_frames"]

# Rows of query frames per block of the distance matrix: about 10 MB of float32 distances
# a block for 10,000 reference frames, and few enough blocks that the loop costs nothing.
_BLOCK_ROWS = 256


class FrameIndex:
    """Reference frames prepared for repeated exact nearest-frame searches.

    The searches of :func:`nearest_frames`, without preparing the reference
    frames again for every call: a stream searches one frame at a time.
    Copying or pickling an index keeps the reference frames and groups only;
    the float32 copies are rebuilt.

    Parameters
    ----------
    reference : array-like of shape (n_reference, n_features)
        Reference frames.
    groups : array-like of int, shape (n_reference,), default=None
        Group of every reference frame; queries with groups never find
        frames of their own group.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.neighbors import FrameIndex
    >>> index = FrameIndex(np.array([[0.0], [1.0], [1.0], [5.0]]))
    >>> index.nearest(np.array([[0.9], [4.0]]), 2).tolist()
    [[1, 2], [3, 1]]
    """

    def __init__(self, reference, groups=None):
        self.reference = np.asarray(reference, dtype=np.float64)
        self.groups = None if groups is None else np.asarray(groups)
        self._prepare()

    def _prepare(self):
        """The float64 norms of the ranking; the float32 copies of the screening and their error."""
        self._norms = np.einsum("ij,ij->i", self.reference, self.reference)
        # Centred for the screening only: smaller magnitudes, so a tighter rounding bound and
        # fewer candidates; the ranking reads the frames as given.
        self._centre = self.reference.mean(axis=0) if len(self.reference) else 0.0
        centred = self.reference - self._centre
        # Transposed once: a query's screening is one matrix-vector product.
        self._screen_t = np.ascontiguousarray(centred.T, dtype=np.float32)
        centred_norms = np.einsum("ij,ij->i", centred, centred)
        self._screen_norms = centred_norms.astype(np.float32)
        self._largest_norm = float(np.sqrt(centred_norms.max(initial=0.0)))
        self._error_scale = (self.reference.shape[1] + 4) * float(np.finfo(np.float32).eps)

    def __getstate__(self):
        return {"reference": self.reference, "groups": self.groups}

    def __setstate__(self, state):
        self.__dict__.update(state)
        self._prepare()

    def nearest(self, queries, n_neighbors, *, groups=None):
        """Indices of the ``n_neighbors`` nearest reference frames of every query, nearest first.

        Parameters
        ----------
        queries : array-like of shape (n_queries, n_features)
        n_neighbors : int
            Neighbours to return; at most the number of reference frames a
            query may see.
        groups : array-like of int, shape (n_queries,), default=None
            Group of every query frame; needs the index's groups.

        Returns
        -------
        indices : ndarray of int, shape (n_queries, n_neighbors)
            Ties (equal float64 distances) by reference frame.
        """
        queries = np.asarray(queries, dtype=np.float64)
        if (groups is None) != (self.groups is None):
            raise ValueError(
                "Give groups of both the queries and the reference frames, or neither."
            )
        indices = np.empty((len(queries), n_neighbors), dtype=np.intp)
        for start in range(0, len(queries), _BLOCK_ROWS):
            block = slice(start, start + _BLOCK_ROWS)
            block_groups = None if groups is None else np.asarray(groups)[block]
            indices[block] = self._nearest_block(queries[block], n_neighbors, block_groups)
        return indices

    def _nearest_block(self, queries, k, groups):
        """One block of queries: screen in float32, rank the candidates in float64.

        Distances are ``|r|^2 - 2 q.r``: ``|q - r|^2`` up to ``|q|^2``, which
        does not change a query's order (the screening's are of the centred
        frames, the same up to another constant of the query).
        """
        centred = queries - self._centre
        screened = self._screen_norms - 2 * (centred.astype(np.float32) @ self._screen_t)
        if groups is not None:
            screened[groups[:, None] == self.groups[None, :]] = np.inf
        kth = np.partition(screened, k - 1, axis=1)[:, k - 1]
        # Both the k-th screened distance and a candidate's are off by at most the error
        # bound, so every frame of the exact k nearest is within two bounds of the k-th.
        limit = kth + 2 * self._screening_error(centred)
        # Flat indices: np.nonzero of a 2D mask costs ten times as much for one query.
        rows, candidates = np.divmod(np.flatnonzero(screened <= limit[:, None]), len(self._norms))
        exact = self._norms[candidates] - 2 * np.einsum(
            "ij,ij->i", queries[rows], self.reference[candidates]
        )
        # By query, then distance, then reference frame.
        order = np.lexsort((candidates, exact, rows))
        first = np.searchsorted(rows[order], np.arange(len(queries)))
        return candidates[order[first[:, None] + np.arange(k)]]

    def _screening_error(self, centred):
        """A bound on the error of the float32 distances of every query (twice the analysis).

        Rounding the operands to float32 and a dot product of ``d`` terms err
        by at most ``(d + 2) u |q| |r|`` (``u`` the unit roundoff), the norms
        and the subtraction by ``u`` of their magnitudes; float64 is exact
        beside it. ``eps = 2 u``.
        """
        reach = np.sqrt(np.einsum("ij,ij->i", centred, centred)) * self._largest_norm
        return self._error_scale * (self._largest_norm**2 + 2 * reach)


def nearest_frames(queries, reference, n_neighbors, *, query_groups=None, reference_groups=None):
    """Indices of the nearest reference frames of every query frame (Euclidean).

    Exact, brute-force search in blocks of query rows (see
    :class:`FrameIndex`, which keeps the prepared reference frames for
    repeated searches). With groups, a query frame never finds reference
    frames of its own group (e.g. of its own sequence).

    Parameters
    ----------
    queries : ndarray of shape (n_queries, n_features)
    reference : ndarray of shape (n_reference, n_features)
    n_neighbors : int
        Neighbours to return; at most the number of reference frames a query
        may see.
    query_groups, reference_groups : ndarray of int, default=None
        Group of every query and reference frame; both or neither.

    Returns
    -------
    indices : ndarray of shape (n_queries, n_neighbors)
        Nearest first; ties (equal float64 distances) by reference frame.

    Examples
    --------
    >>> import numpy as np
    >>> from sksom.neighbors import nearest_frames
    >>> reference = np.array([[0.0], [1.0], [5.0]])
    >>> nearest_frames(np.array([[0.9], [4.0]]), reference, 2).tolist()
    [[1, 0], [2, 1]]
    >>> nearest_frames(reference, reference, 1, query_groups=np.array([0, 0, 1]),
    ...                reference_groups=np.array([0, 0, 1])).tolist()
    [[2], [2], [1]]
    """
    index = FrameIndex(reference, reference_groups)
    return index.nearest(queries, n_neighbors, groups=query_groups)
