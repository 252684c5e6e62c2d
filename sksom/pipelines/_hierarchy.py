"""The thesis's hierarchy as one sklearn Pipeline."""

import numbers

from sklearn.decomposition import PCA

from ..features import TemporalPyramid
from ..hierarchy import MapLabelClassifier, MapLikelihoodClassifier, OrderedVectorEncoder
from ..maps import GrowingGridTransformer, SOMTransformer
from ..preprocessing import FrameWise
from ..skeleton import get_layout
from ._chunked import SequencePipeline
from ._preprocessing import make_preprocessing

__all__ = ["ENCODINGS", "MAP_KINDS", "VARIANTS", "make_action_pipeline"]

MAP_KINDS = ("som", "growing_grid")
"""The kinds of map `make_action_pipeline` builds as its first and second map."""

ENCODINGS = ("prototype", "coordinates")

VARIANTS = ("likelihood", "pyramid", "ordered", "thesis")

# Defaults of every variant, chosen inside the training subjects (benchmarks/select_defaults.py);
# the likelihood variant's activation_contrast and its labelling layer's class prior by the
# combined selection over MSR-Action3D, PRECOG and generic8 (select_defaults.py --combined).
_VARIANT_DEFAULTS = {
    "likelihood": {
        "first_n_rows": 60, "first_n_columns": 60, "activation_contrast": 8.0,
        "dynamics": "moving_pose", "n_components": 40,
    },
    "pyramid": {
        "first_n_rows": 30, "first_n_columns": 30, "levels": 3, "activation_contrast": 4.0,
        "labelling": "softmax", "C": 10.0, "dynamics": "moving_pose",
    },
    "ordered": {
        "second": "som", "encoding": "prototype", "first_n_rows": 25, "first_n_columns": 25,
        "second_n_rows": 30, "second_n_columns": 30, "second_n_epochs": 20,
        "n_components": 20, "length": 20, "labelling": "delta", "C": 10.0,
        "dynamics": (0, 1, 2),
    },
}  # fmt: skip
_VARIANT_DEFAULTS["thesis"] = {
    **_VARIANT_DEFAULTS["ordered"],
    "encoding": "coordinates",
    "length": "max",
}


def _two_d_with_bones(layout):
    if layout is None:
        return False
    skeleton = get_layout(layout)
    return skeleton.n_dims == 2 and len(skeleton.bones) > 0


# The likelihood variant's defaults for 2-D keypoints, chosen by leave-one-subject-out on
# MSR-Action3D's training subjects seen by a pinhole camera
# (benchmarks/pose_estimators.py --part select): the depth of the bones from their
# foreshortening and no ego frame, 0.854 against 0.840 with the image-plane frame and
# without the depth; a first map of 70 x 70, 0.867.
_TWO_D_LIKELIHOOD = {"ego": None, "foreshortening": True}

# The likelihood variant's labelling layer: the classes weighed by their shares of the training
# actions (select_defaults.py --combined, with activation_contrast 8: the worse of the inner
# scores on MSR-Action3D, PRECOG and generic8 0.865 against the default's 0.828).
_LIKELIHOOD_LABEL = {"fit_prior": True}
_TWO_D_LIKELIHOOD_MAP = 70
# ... and on 2-D keypoints also the thirds of the action beside the whole, frames weighted by
# how much they tell the classes apart (benchmarks/pose_estimators.py --part labelling: 0.892
# against 0.861, a paired gain of 0.032 over a standard error of 0.013).
_TWO_D_LIKELIHOOD_LABEL = {**_LIKELIHOOD_LABEL, "n_parts": 3, "weighting": "certainty"}


def _activity_ego(layout):
    """The ego frame of the pyramid variant: none in 3-D, the image plane's in 2-D.

    By leave-one-subject-out on MSR-Action3D's training subjects seen by a
    pinhole camera, the likelihood variant scored 0.840 with it against 0.816
    without (``benchmarks/pose_estimators.py --part select``).
    """
    two_d = layout is not None and get_layout(layout).n_dims == 2
    return "robust" if two_d else None


def _check_grid_size(step, options):
    """``(n_rows, n_columns)`` of a map from the options, or a ValueError naming the option."""
    size = []
    for dimension in ("n_rows", "n_columns"):
        name, value = f"{step}_{dimension}", options[f"{step}_{dimension}"]
        if not isinstance(value, numbers.Integral) or isinstance(value, bool) or value < 1:
            raise ValueError(f"{name} must be a positive int; got {value!r}.")
        size.append(int(value))
    return tuple(size)


def _make_map(kind, size, output, n_epochs, random_state, **options):
    if kind not in MAP_KINDS:
        raise ValueError(f"Unknown map kind {kind!r}; choose one of {', '.join(MAP_KINDS)}.")
    n_rows, n_columns = size
    if kind == "growing_grid":
        # The grid grows to its own shape; the given size only bounds its number of units.
        # A tenth of Fritzke's steps per unit reaches nearly the same quantisation error
        # (docs/growing_grid.md) in a tenth of the time.
        return GrowingGridTransformer(
            max_units=n_rows * n_columns, growth_steps=3, fine_tuning_steps=10,
            output=output, random_state=random_state, **options,
        )  # fmt: skip
    return SOMTransformer(
        n_rows,
        n_columns,
        algorithm="batch",
        n_epochs=n_epochs,
        init="pca",
        output=output,
        random_state=random_state,
        **options,
    )


def _projection(n_components, random_state, **options):
    """The ``project`` steps onto ``n_components`` principal components: none for "all"."""
    valid_components = n_components == "all" or (
        isinstance(n_components, numbers.Integral) and not isinstance(n_components, bool)
        and n_components >= 1
    )  # fmt: skip
    if not valid_components:
        raise ValueError(f"n_components must be a positive int or 'all'; got {n_components!r}.")
    if n_components == "all":
        return []
    pca = PCA(n_components=n_components, random_state=random_state, **options)
    return [("project", FrameWise(pca))]


def _first_layer(kind, size, n_epochs, encoding, n_components, random_state):
    """The first map, and for prototypes the projection of their postures."""
    if encoding not in ENCODINGS:
        raise ValueError(f"Unknown encoding {encoding!r}; choose one of {', '.join(ENCODINGS)}.")
    projection = _projection(n_components, random_state)
    if encoding == "coordinates":
        return [("first", _make_map(kind, size, "coordinates", n_epochs, random_state))]
    return [("first", _make_map(kind, size, "prototype", n_epochs, random_state)), *projection]


def make_action_pipeline(
    first="som",
    second=None,
    *,
    variant="likelihood",
    encoding=None,
    first_n_rows=None,
    first_n_columns=None,
    second_n_rows=None,
    second_n_columns=None,
    first_n_epochs=10,
    second_n_epochs=None,
    n_components=None,
    length=None,
    levels=None,
    activation_contrast=None,
    labelling=None,
    C=None,
    dynamics=None,
    standardize=False,
    random_state=None,
    **preprocessing,
):
    """The hierarchical SOM architecture for action recognition as a Pipeline.

    Preprocessing (see :func:`make_preprocessing`) → a first map of postures
    → an encoding of every sequence's path over that map → [a second map of
    whole actions] → a labelling layer that turns it into a class. Every
    parameter of every stage stays reachable with ``set_params``
    (``"first__n_rows"``, ``"label__alpha"``, ...), for tuning; the step
    names are API (``docs/index.md``, "Names"). There are four
    variants, each with its own defaults (``docs/hierarchy.md``):

    - ``"likelihood"`` (default): the first map's activity of every frame,
      sharpened around the winner (``activation_contrast``), labelled frame
      by frame: every class is a distribution over the map's units, and a
      sequence gets the class under which its frames' activity is most likely,
      the classes weighed by their shares of the training sequences
      (:class:`~sksom.hierarchy.MapLikelihoodClassifier` with
      ``fit_prior=True``). Frames are Moving
      Pose descriptors (``dynamics="moving_pose"``) without an ego frame,
      projected on their first 40 principal components (``n_components``);
      the SOM computes in float32 and trains on every 2nd frame of each
      sequence (``first__dtype="float32"``, ``first__frame_stride=2``). These
      three speed options fit in about a fifth of the time of the float64
      map trained on all 180 features of every frame, no less accurate
      inside the training subjects (0.889 leave-one-subject-out against
      0.878; ``benchmarks/speed_options.py``, ``docs/maps.md``);
      ``make_action_pipeline(n_components="all").set_params(first__dtype="float64",
      first__frame_stride=1)`` is that slower map.
    - ``"pyramid"``: the same first map, its activity averaged over a
      temporal pyramid of ``levels`` (the whole sequence, its halves, its
      quarters, ...: :class:`~sksom.features.TemporalPyramid`), labelled by a
      softmax network (``MapLabelClassifier("softmax")``).
    - ``"ordered"``: Gharaee's layers — ordered vectors of the first map's key
      activations (:class:`~sksom.hierarchy.OrderedVectorEncoder`) → a second
      map, whose activity a delta-rule network labels — with the winners
      encoded by their *prototypes* projected on ``n_components`` principal
      components, and the thesis's preprocessing (ego frame, link scaling,
      dynamics 0+1+2).
    - ``"thesis"``: the thesis's configuration: ``"ordered"`` with the
      winners' grid coordinates (``encoding="coordinates"``) and ordered
      vectors as long as the longest training sequence (``length="max"``).

    The defaults of every variant were chosen by leave-one-subject-out
    cross-validation inside the training subjects of MSR-Action3D's
    cross-subject protocol (``benchmarks/select_defaults.py`` reruns it);
    the likelihood variant's contrast and class prior inside those of
    MSR-Action3D, PRECOG and MSR-Action3D's 8 arm points together
    (``--combined``, ``docs/evaluation.md``).

    Parameters
    ----------
    first : {"som", "growing_grid"}, default="som"
        Kind of the first map: Kohonen's SOM, or Fritzke's growing grid
        (which grows up to the units of the given grid size).
    second : {"som", "growing_grid"}, default=None
        Kind of the second map (``"som"``; for ``"ordered"`` and ``"thesis"``).
    variant : {"likelihood", "pyramid", "ordered", "thesis"}, default="likelihood"
        Architecture above the first map, see above.
    encoding : {"prototype", "coordinates"}, default=None
        What the ordered vectors are made of: the winners' prototypes
        (``"ordered"``) or their grid coordinates (``"thesis"``).
    first_n_rows, first_n_columns : int, default=None
        Grid size of the first map (step ``first``): 60 × 60 for
        ``"likelihood"`` (70 × 70 on 2-D keypoints), 30 × 30 for ``"pyramid"``, 25 × 25
        otherwise. A growing grid grows up to ``n_rows * n_columns`` units.
    second_n_rows, second_n_columns : int, default=None
        Grid size of the second map (step ``second``), 30 × 30.
    first_n_epochs : int, default=10
        Training epochs of the first SOM (batch training); growing grids
        follow their own growth and fine-tuning schedule.
    second_n_epochs : int, default=None
        Training epochs of the second SOM, 20.
    n_components : int or "all", default=None
        Principal components of the prototypes (``encoding="prototype"``), 20;
        for ``"likelihood"``, of the frames before the first map (a
        ``project`` step fitted on the training frames; a speed option,
        measured in ``docs/maps.md``), 40 before a SOM and ``"all"`` before a
        growing grid (not measured with a projection). ``"all"`` keeps the
        full vectors.
    length : int or {"max", "mean", "median"}, default=None
        Points of the ordered vectors: 20, or ``"max"`` for ``"thesis"``.
    levels : int, default=None
        Levels of the temporal pyramid (``"pyramid"``), 3.
    activation_contrast : float, default=None
        Exponent of the first map's max-normalised activity, 8 for
        ``"likelihood"`` and 4 for ``"pyramid"``: a frame excites its winner
        and, less and less, the units whose weights are nearly as close.
    labelling : {"delta", "vote", "softmax"}, default=None
        Rule of the labelling layer of the pooled and ordered variants
        (:class:`MapLabelClassifier`): ``"softmax"`` for ``"pyramid"``,
        ``"delta"`` for ``"ordered"`` and ``"thesis"``.
    C : float, default=None
        Inverse L2 penalty of the softmax labelling layer, 10.
    dynamics : tuple of int or "moving_pose", default=None
        Frame features of the preprocessing: ``"moving_pose"`` for
        ``"likelihood"`` and ``"pyramid"``, positions, velocities and
        accelerations ``(0, 1, 2)`` otherwise.
    standardize : bool, default=False
        Standardise the features of the preprocessing.
    random_state : int, RandomState instance or None, default=None
        Seeds the maps, the projection and the labelling layer.
    **preprocessing
        Other options of :func:`make_preprocessing` (``joints``, ``n_joints``,
        ``ego``, ...); ``"likelihood"`` and ``"pyramid"`` set ``ego=None``
        unless given (``"pyramid"`` on 2-D keypoints: ``"robust"``, the
        frame in the image plane). On 2-D keypoints of a layout with bones,
        ``"likelihood"`` also sets ``foreshortening=True``: every joint gets
        the depth of its bone from its foreshortening
        (:class:`~sksom.preprocessing.ForeshorteningDepth`), and its
        labelling layer also scores the thirds of the action, frames
        weighted by their certainty (``label__n_parts=3``,
        ``label__weighting="certainty"``), both chosen inside the training
        subjects (``docs/pose_estimators.md``).

    Returns
    -------
    pipeline : SequencePipeline
        A :class:`~sklearn.pipeline.Pipeline` whose per-frame steps run chunk
        by chunk of sequences (``chunk_frames``) up to the step that encodes
        each sequence as one row (``"pyramid"``, ``"ordered"``, ``"thesis"``)
        or into the likelihood labelling layer (``"likelihood"``), so that
        the first map's per-frame activity is never held for all frames at
        once.

    Examples
    --------
    >>> from sksom.pipelines import make_action_pipeline
    >>> pipe = make_action_pipeline(random_state=0)
    >>> [name for name, _ in pipe.steps]
    ['clean', 'links', 'dynamics', 'flatten', 'project', 'first', 'label']
    >>> pipe.named_steps["first"].dtype, pipe.named_steps["first"].frame_stride
    ('float32', 2)
    >>> [name for name, _ in make_action_pipeline(variant="pyramid").steps][-3:]
    ['first', 'pool', 'label']
    >>> [name for name, _ in make_action_pipeline(variant="ordered").steps][-5:]
    ['first', 'project', 'encode', 'second', 'label']
    >>> [name for name, _ in make_action_pipeline(variant="thesis").steps][-4:]
    ['first', 'encode', 'second', 'label']
    """
    if variant not in VARIANTS:
        raise ValueError(f"Unknown variant {variant!r}; choose one of {', '.join(VARIANTS)}.")
    given = {
        "second": second, "encoding": encoding, "first_n_rows": first_n_rows,
        "first_n_columns": first_n_columns, "second_n_rows": second_n_rows,
        "second_n_columns": second_n_columns, "length": length, "levels": levels,
        "second_n_epochs": second_n_epochs, "activation_contrast": activation_contrast,
        "labelling": labelling,
        "C": C, "dynamics": dynamics, "n_components": n_components,
    }  # fmt: skip
    layout = preprocessing.get("layout", "msr_action3d")
    two_d_likelihood = variant == "likelihood" and _two_d_with_bones(layout)
    if two_d_likelihood:
        for option, value in _TWO_D_LIKELIHOOD.items():
            preprocessing.setdefault(option, value)
        for option in ("first_n_rows", "first_n_columns"):
            given[option] = _TWO_D_LIKELIHOOD_MAP if given[option] is None else given[option]
    options = _variant_options(variant, given)
    activity = variant in ("likelihood", "pyramid")  # labelled from every frame's activity
    if activity:
        preprocessing.setdefault("ego", _activity_ego(layout))
    steps = make_preprocessing(
        dynamics=options["dynamics"], standardize=standardize, **preprocessing
    )
    first_size = _check_grid_size("first", options)
    if activity:
        # Every frame excites its winner and, less and less, the units nearly as close.
        map_options = {
            "activation_normalize": True,
            "activation_contrast": options["activation_contrast"],
        }
        if variant == "likelihood":
            # The covariance's eigenvectors (one pass over the training frames) give the
            # principal components; fewer features cut the first map's fit and matching.
            steps += _projection(
                _likelihood_components(first, n_components, options), random_state,
                svd_solver="covariance_eigh",
            )  # fmt: skip
        if variant == "likelihood" and first == "som":
            # 40 components, float32 and every 2nd frame for the map's training: the fastest
            # of the timed options costing at most one point of the float64 map trained on
            # all 180 features of every frame, leave-one-training-subject-out (0.889 against
            # its 0.878; benchmarks/speed_options.py, docs/maps.md), at 0.22 of its fit time.
            map_options.update(dtype="float32", frame_stride=2)
        if variant == "pyramid" and first == "som":
            # float32 halves the memory and a third of the fit time at the accuracy of
            # float64 (leave-one-training-subject-out within 1 point,
            # benchmarks/speed_options.py).
            map_options["dtype"] = "float32"
        steps.append(
            ("first", _make_map(first, first_size, "activation", first_n_epochs, random_state, **map_options))
        )  # fmt: skip
    if variant == "likelihood":
        label = _TWO_D_LIKELIHOOD_LABEL if two_d_likelihood else _LIKELIHOOD_LABEL
        return SequencePipeline([*steps, ("label", MapLikelihoodClassifier(**label))])
    labeller = MapLabelClassifier(
        options["labelling"], learning_rate=0.02, max_iter=300, C=options["C"],
        random_state=random_state,
    )  # fmt: skip
    if variant == "pyramid":
        steps += [
            ("pool", TemporalPyramid(levels=options["levels"], velocity=False)),
            ("label", labeller),
        ]
        return SequencePipeline(steps)
    second_size = _check_grid_size("second", options)
    steps += _first_layer(
        first,
        first_size,
        first_n_epochs,
        options["encoding"],
        options["n_components"],
        random_state,
    )
    # A Gaussian activity of the squared distance, three map resolutions wide, gives the
    # labelling layer graded evidence from the units around the winner (an RBF network).
    activation = {"activation_distance": "squared", "activation_contrast": 1 / 3}
    second_map = _make_map(
        options["second"], second_size, "activation", options["second_n_epochs"], random_state,
        **activation,
    )  # fmt: skip
    steps += [
        ("encode", OrderedVectorEncoder(length=options["length"])),
        ("second", second_map),
        ("label", labeller),
    ]
    return SequencePipeline(steps)


def _likelihood_components(first, n_components, options):
    """The likelihood variant's projection: its default of 40 is the SOM's.

    The growing grid was not measured with a projection and keeps every feature unless
    ``n_components`` is given.
    """
    if first != "som" and n_components is None:
        return "all"
    return options["n_components"]


def _variant_options(variant, given):
    """The variant's defaults updated with the options given (not None)."""
    defaults = _VARIANT_DEFAULTS[variant]
    foreign = sorted(
        name for name, value in given.items() if value is not None and name not in defaults
    )
    if foreign:
        raise ValueError(
            f"variant={variant!r} has no {', '.join(foreign)} (a second map, ordered vectors or a "
            "pyramid belong to other variants); use variant='ordered' or 'pyramid'."
        )
    return {**defaults, **{name: value for name, value in given.items() if value is not None}}
