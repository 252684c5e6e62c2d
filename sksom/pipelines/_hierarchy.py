"""The thesis's hierarchy as one sklearn Pipeline."""

from sklearn.pipeline import Pipeline

from ..hierarchy import MapLabelClassifier, OrderedVectorEncoder
from ..maps import SOMTransformer
from ._preprocessing import make_preprocessing

__all__ = ["MAP_KINDS", "make_action_pipeline"]

MAP_KINDS = ("som",)


def _make_map(kind, shape, output, n_epochs, random_state):
    if kind not in MAP_KINDS:
        raise ValueError(f"Unknown map kind {kind!r}; choose one of {', '.join(MAP_KINDS)}.")
    n_rows, n_columns = shape
    return SOMTransformer(
        n_rows,
        n_columns,
        algorithm="batch",
        n_epochs=n_epochs,
        init="pca",
        output=output,
        random_state=random_state,
    )


def make_action_pipeline(
    first="som",
    second="som",
    *,
    first_shape=(15, 15),
    second_shape=(12, 12),
    first_epochs=10,
    second_epochs=20,
    length="max",
    labelling="delta",
    random_state=None,
    **preprocessing,
):
    """The hierarchical SOM architecture for action recognition as a Pipeline.

    The stages of Gharaee (2018): preprocessing (see
    :func:`make_preprocessing`) → a first map of postures, whose winner
    coordinates make each sequence a trajectory → ordered vectors of the
    trajectory's key activations → a second map of whole actions → the
    labelling layer. Every parameter of every stage stays reachable with
    ``set_params`` (``"first__n_rows"``, ``"encode__length"``, ...), for tuning.

    Parameters
    ----------
    first, second : {"som"}, default="som"
        Kind of the first and second map.
    first_shape, second_shape : tuple of int, default=(15, 15) and (12, 12)
        Grid shape of each map.
    first_epochs, second_epochs : int, default=10 and 20
        Training epochs of each map (batch training).
    length : int or {"max", "mean", "median"}, default="max"
        Points of the ordered vectors (:class:`OrderedVectorEncoder`).
    labelling : {"delta", "vote"}, default="delta"
        Rule of the labelling layer (:class:`MapLabelClassifier`).
    random_state : int, RandomState instance or None, default=None
        Seeds the maps and the labelling layer.
    **preprocessing
        Options of :func:`make_preprocessing` (``joints``, ``dynamics``, ...).

    Returns
    -------
    pipeline : sklearn.pipeline.Pipeline

    Examples
    --------
    >>> from sksom.pipelines import make_action_pipeline
    >>> pipe = make_action_pipeline(dynamics=(0, 1), random_state=0)
    >>> [name for name, _ in pipe.steps][-4:]
    ['first', 'encode', 'second', 'label']
    """
    steps = make_preprocessing(**preprocessing)
    steps += [
        ("first", _make_map(first, first_shape, "coordinates", first_epochs, random_state)),
        ("encode", OrderedVectorEncoder(length=length)),
        ("second", _make_map(second, second_shape, "activation", second_epochs, random_state)),
        ("label", MapLabelClassifier(labelling, random_state=random_state)),
    ]
    return Pipeline(steps)
