"""Frame-wise application of a scikit-learn transformer to sequences."""

import numbers
import warnings

import numpy as np
from sklearn.base import clone
from sklearn.decomposition import PCA
from sklearn.utils import get_tags
from sklearn.utils.metaestimators import available_if
from sklearn.utils.validation import check_is_fitted

from ..base import BaseSequenceTransformer, PerFrameMixin
from ..utils._sequences import last_frames
from ..utils._sklearn_compat import HasMethods
from ._common import frame_feature_names

__all__ = ["FrameWise"]


def _at_most_as_many_components(estimator, n_frames, n_features):
    """A reducer asked for more components than the frames have keeps as many as they allow.

    A data set of short sequences can have fewer training frames than, say, the 20
    principal components a pipeline asks for; the projection then keeps all it can
    (``min(n_frames, n_features)``) instead of failing, and says so.
    """
    wanted = estimator.get_params().get("n_components")
    possible = min(n_frames, n_features)
    if _is_count(wanted) and wanted > possible:
        warnings.warn(
            f"FrameWise: {n_frames} training frame(s) of {n_features} value(s) "
            f"allow at most {possible} components; {type(estimator).__name__} keeps "
            f"{possible} instead of n_components={wanted}.",
            UserWarning,
            stacklevel=4,
        )
        estimator.set_params(n_components=possible)
    return estimator


def _is_count(value):
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def _fits_from_moments(step):
    """A PCA on the covariance's eigenvectors: the frames' summed moments fit it."""
    pca = step.estimator
    return (
        isinstance(pca, PCA) and pca.svd_solver == "covariance_eigh" and _is_count(pca.n_components)
    )


def _pca_from_moments(pca, n_frames, sums, products):
    """A fitted clone of ``pca`` from the frames' count, column sums and ``XᵀX``.

    The covariance's eigenvectors, as ``svd_solver="covariance_eigh"`` finds
    them from all frames at once (equal to rounding): descending variances,
    each component's largest loading positive.
    """
    n_features = sums.shape[0]
    if n_frames < 2:
        raise ValueError(f"A projection needs at least 2 training frames, got {n_frames}.")
    mean = sums / n_frames
    covariance = (products - n_frames * np.outer(mean, mean)) / (n_frames - 1)
    variances, vectors = np.linalg.eigh(covariance)
    variances, components = np.maximum(variances[::-1], 0.0), vectors[:, ::-1].T
    largest = np.argmax(np.abs(components), axis=1)
    components *= np.sign(components[np.arange(n_features), largest])[:, None]
    fitted = _at_most_as_many_components(clone(pca), n_frames, n_features)
    kept = fitted.n_components
    fitted.n_features_in_, fitted.n_samples_, fitted.n_components_ = n_features, n_frames, kept
    fitted.mean_, fitted.components_ = mean, components[:kept].copy()
    fitted.explained_variance_ = variances[:kept].copy()
    fitted.explained_variance_ratio_ = fitted.explained_variance_ / variances.sum()
    fitted.singular_values_ = np.sqrt(fitted.explained_variance_ * (n_frames - 1))
    fitted.noise_variance_ = variances[kept:].mean() if kept < min(n_features, n_frames) else 0.0
    return fitted


class FrameWise(PerFrameMixin, BaseSequenceTransformer):
    """Lift a 2D scikit-learn transformer to collections of sequences.

    ``fit`` fits a clone of ``estimator`` on all training frames at once (each
    frame flattened to one row); ``transform`` applies it to every frame of
    every sequence. Use it to standardise (``StandardScaler``) or reduce
    (``PCA``) features before a map, so that the statistics come from the
    training frames only.

    The inner estimator is fitted without labels: sksom's targets belong to
    whole sequences, not to frames, so supervised transformers do not apply.

    Parameters
    ----------
    estimator : estimator object
        A transformer with ``fit`` and ``transform`` on 2D arrays; it is cloned.

    Attributes
    ----------
    estimator_ : estimator object
        The fitted clone of ``estimator``.
    n_features_in_ : int
        Number of values of an input frame.
    frame_shape_in_ : tuple of int
        Shape of an input frame; the output frames are always flat
        ``(n_features_out,)``.

    Examples
    --------
    >>> import numpy as np
    >>> from sklearn.preprocessing import StandardScaler
    >>> from sksom.preprocessing import FrameWise
    >>> X = [np.array([[0.0], [2.0]]), np.array([[4.0]])]
    >>> scaled = FrameWise(StandardScaler()).fit_transform(X)
    >>> [s.ravel().round(3).tolist() for s in scaled]
    [[-1.225, 0.0], [1.225]]
    """

    _parameter_constraints = {"estimator": [HasMethods(["fit", "transform"])]}

    def __init__(self, estimator):
        self.estimator = estimator

    @property
    def _ensure_finite(self):
        return not get_tags(self.estimator).input_tags.allow_nan

    def _fit(self, batch, y):
        frames = batch.flat_frames
        self.estimator_ = _at_most_as_many_components(clone(self.estimator), *frames.shape).fit(
            frames
        )

    # A PCA from the covariance's eigenvectors is also fitted from moments summed over parts
    # of the frames, chunk by chunk (SequencePipeline) or partition by partition on a
    # cluster (fit_pipeline_distributed), never holding all frames.

    @available_if(_fits_from_moments)
    def _fit_statistics(self, batch, y=None):
        """The frames' count, column sums and ``XᵀX`` in float64: sums over parts add up."""
        frames = batch.flat_frames.astype(np.float64, copy=False)
        return (np.array(float(frames.shape[0])), frames.sum(axis=0), frames.T @ frames)

    @available_if(_fits_from_moments)
    def _fit_from_statistics(self, statistics):
        """``estimator_`` from summed :meth:`_fit_statistics` (after validation)."""
        count, sums, products = statistics
        self.estimator_ = _pca_from_moments(self.estimator, int(count), sums, products)

    def prepared(self):
        """This fitted step for many small calls: a PCA inside as its bare projection.

        sklearn's ``PCA.transform`` validates its input at every call, which
        for one frame costs more than the projection; other estimators run
        through their ``transform``.

        Returns
        -------
        prepared : FrameWise or object with ``look_back`` and ``transform_last``
        """
        check_is_fitted(self)
        if isinstance(self.estimator_, PCA):
            return _PreparedProjection(self.estimator_)
        return self

    def _transform(self, batch):
        prepared = self.prepared()
        if prepared is not self:  # a PCA's bare projection
            # The frames were validated before the first step: sklearn's checks of them
            # in every chunk cost as much as the projection.
            return batch.with_frames(prepared.project(batch.flat_frames))
        transformed = self.estimator_.transform(batch.flat_frames)
        return batch.with_frames(np.asarray(transformed))

    def get_feature_names_out(self, input_features=None):
        """Names of the output features, as the inner estimator gives them.

        Parameters
        ----------
        input_features : array-like of str, default=None
            Names of the flattened input features; by default those seen in
            ``fit`` or ``x0, x1, ...``.

        Returns
        -------
        feature_names_out : ndarray of str
        """
        check_is_fitted(self)
        names = frame_feature_names(self, input_features).ravel()
        return self.estimator_.get_feature_names_out(names)

    def __sklearn_tags__(self):
        tags = super().__sklearn_tags__()
        inner = get_tags(self.estimator)
        tags.input_tags.allow_nan = inner.input_tags.allow_nan
        tags.transformer_tags.preserves_dtype = inner.transformer_tags.preserves_dtype
        return tags


class _PreparedProjection(PerFrameMixin):
    """A fitted PCA's transform (sklearn's formula, whitening included) without validation."""

    def __init__(self, pca):
        self.components_t = pca.components_.T
        self.centre = pca.mean_.reshape(1, -1) @ self.components_t
        self.scale = None
        if pca.whiten:
            eps = np.finfo(pca.explained_variance_.dtype).eps
            self.scale = np.maximum(np.sqrt(pca.explained_variance_), eps)

    def transform_last(self, batch, n_frames=1):
        batch = last_frames(batch, n_frames)
        return batch.with_frames(self.project(batch.flat_frames))

    def project(self, frames):
        """``PCA.transform`` of validated flat frames ``(n, F)``."""
        projected = frames @ self.components_t
        projected -= self.centre
        if self.scale is not None:
            projected /= self.scale
        return projected
