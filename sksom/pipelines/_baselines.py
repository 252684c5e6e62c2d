"""SVM baselines on the same preprocessing as the hierarchy."""

from sklearn.decomposition import KernelPCA
from sklearn.pipeline import FeatureUnion, Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC, LinearSVC

from ..features import CovarianceDescriptor, TemporalPyramid, TemporalResampler
from ._preprocessing import make_preprocessing

__all__ = ["make_covariance_baseline", "make_svm_baseline"]


def make_svm_baseline(
    *,
    kernel="rbf",
    n_frames=20,
    pyramid=3,
    C=None,
    dynamics="moving_pose",
    random_state=None,
    **preprocessing,
):
    """A fixed-length featuriser and an SVM, after the hierarchy's preprocessing.

    Every sequence is resampled to ``n_frames`` frames (and, with ``pyramid``,
    summarised by a temporal pyramid of means and velocities); the features
    are standardised and fed to an SVM. The preprocessing steps are those of
    :func:`make_preprocessing`, so the baseline sees what the maps see.
    ``C``, ``dynamics`` and ``ego`` were chosen by leave-one-subject-out
    cross-validation inside the training subjects of MSR-Action3D's
    cross-subject protocol (``benchmarks/select_defaults.py``).

    Parameters
    ----------
    kernel : {"rbf", "linear"}, default="rbf"
        ``SVC(kernel="rbf")`` or ``LinearSVC``.
    n_frames : int, default=20
        Frames of the temporal resampling.
    pyramid : int or None, default=3
        Levels of the temporal pyramid added to the resampled frames; ``None``
        for resampling alone.
    C : float, default=None
        Regularisation; 10 for the RBF kernel and 0.0001 for the linear one by
        default (with standardised features).
    dynamics : tuple of int or "moving_pose", default="moving_pose"
        Frame features of the preprocessing (:func:`make_preprocessing`):
        Moving Pose descriptors, or orders of dynamics such as ``(0, 1)``.
    random_state : int, RandomState instance or None, default=None
        Seeds ``LinearSVC``'s coordinate descent.
    **preprocessing
        Other options of :func:`make_preprocessing`; ``ego=None`` (sensor
        coordinates) unless given.

    Returns
    -------
    pipeline : sklearn.pipeline.Pipeline

    Examples
    --------
    >>> from sksom.pipelines import make_svm_baseline
    >>> [name for name, _ in make_svm_baseline(kernel="linear").steps][-3:]
    ['features', 'standardize', 'svm']
    """
    if kernel not in ("rbf", "linear"):
        raise ValueError(f"kernel must be 'rbf' or 'linear', got {kernel!r}.")
    featurisers = [("resample", TemporalResampler(n_frames=n_frames))]
    if pyramid:
        featurisers.append(("pyramid", TemporalPyramid(levels=pyramid)))
    if kernel == "rbf":
        svm = SVC(C=10.0 if C is None else C, random_state=random_state)
    else:
        svm = LinearSVC(C=1e-4 if C is None else C, max_iter=5000, random_state=random_state)
    preprocessing.setdefault("ego", None)
    steps = make_preprocessing(dynamics=dynamics, **preprocessing)
    steps += [
        ("features", FeatureUnion(featurisers)),
        ("standardize", StandardScaler()),
        ("svm", svm),
    ]
    return Pipeline(steps)


def make_covariance_baseline(
    *,
    levels=3,
    overlap=True,
    C=1.0,
    standardize=False,
    ego=None,
    random_state=None,
    **preprocessing,
):
    """Covariances of the joint positions over a temporal hierarchy, and a linear SVM.

    The Cov3DJ method of Hussein et al. (IJCAI 2013): every sequence becomes
    the upper triangles of the covariance matrices of its joint coordinates
    over the whole sequence and over a hierarchy of (overlapping) windows
    (:class:`~sksom.features.CovarianceDescriptor`); a linear SVM classifies
    them (LIBSVM's linear kernel, one-against-one, as in the paper: with far more
    features than sequences its dual is small). The frames are the hierarchy's preprocessing with positions only
    (:func:`make_preprocessing` with ``dynamics=(0,)``), so the baseline
    sees the joints the maps see. ``C`` and ``standardize`` were chosen by
    leave-one-subject-out cross-validation inside the training subjects of
    MSR-Action3D (``python -m benchmarks.published_baselines --baselines
    Cov3DJ``, which also prints what each other option is worth).

    Parameters
    ----------
    levels : int, default=3
        Levels of the temporal hierarchy (the paper's L).
    overlap : bool, default=True
        Windows shifted by half a window at every level below the first.
    C : float, default=1.0
        Regularisation of the SVM.
    standardize : bool, default=False
        Standardise every entry of the descriptor over the training sequences
        (a step named ``standardize``, ``"passthrough"`` when False).
    ego : {"thesis", "robust"} or None, default=None
        Ego-centred frame of the preprocessing; ``None`` keeps the sensor's
        coordinates, as the paper does (the covariance ignores translation).
    random_state : int, RandomState instance or None, default=None
        Seeds the SVM (used only for its probability estimates).
    **preprocessing
        Other options of :func:`make_preprocessing`.

    Returns
    -------
    pipeline : sklearn.pipeline.Pipeline

    Examples
    --------
    >>> from sksom.pipelines import make_covariance_baseline
    >>> [name for name, _ in make_covariance_baseline().steps][-4:]
    ['covariance', 'standardize', 'span', 'svm']
    """
    steps = make_preprocessing(dynamics=(0,), ego=ego, **preprocessing)
    steps += [
        ("covariance", CovarianceDescriptor(levels=levels, overlap=overlap)),
        ("standardize", StandardScaler() if standardize else "passthrough"),
        # A linear SVM's weights lie in the span of its training vectors, so projecting
        # onto all their principal components changes no decision, only the cost: a few
        # hundred dimensions instead of tens of thousands (found from the sequences' Gram
        # matrix, far smaller than the features' covariance).
        ("span", KernelPCA(kernel="linear", eigen_solver="dense")),
        ("svm", SVC(kernel="linear", C=C, random_state=random_state)),
    ]
    return Pipeline(steps)
