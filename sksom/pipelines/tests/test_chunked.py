"""SequencePipeline: chunk by chunk, the same model and answers as a plain Pipeline."""

import numpy as np
import pytest
from numpy.testing import assert_allclose
from sklearn.pipeline import Pipeline

from sksom.datasets import make_skeleton_actions
from sksom.pipelines import SequencePipeline, make_action_pipeline
from sksom.utils import pad_sequences
from sksom.utils._testing import assert_equal_where_decided


@pytest.fixture(scope="module")
def data():
    return make_skeleton_actions(n_subjects=3, n_repetitions=1, random_state=0)


def _float64_model(variant="pyramid"):
    # float64 maps: then chunks change nothing but the rounding of BLAS and of sums in float64.
    return make_action_pipeline(
        variant=variant, first_n_rows=6, first_n_columns=6, random_state=0
    ).set_params(first__dtype="float64")


def _fitted_pair(variant, chunk_frames, X, y, **params):
    """The chunked and the plain pipeline (with ``params``) fitted on ``X``; their first maps
    equal to rounding."""
    chunked = _float64_model(variant=variant).set_params(chunk_frames=chunk_frames, **params)
    plain = Pipeline(_float64_model(variant=variant).set_params(**params).steps)
    assert isinstance(chunked, SequencePipeline) and isinstance(chunked, Pipeline)
    chunked.fit(X, y)
    plain.fit(X, y)
    assert_allclose(
        chunked.named_steps["first"].weights_,
        plain.named_steps["first"].weights_,
        rtol=1e-9,
        atol=1e-12,
    )
    return chunked, plain


def _assert_same_labels(labels, expected, proba):
    """Labels equal wherever the top two of ``proba`` differ by more than twice the float64
    tolerance (rtol 1e-9, atol 1e-12) at which the probabilities are compared."""
    top_two = np.sort(proba, axis=1)[:, -2:]
    assert_equal_where_decided(
        labels, expected,
        margin=top_two[:, 1] - top_two[:, 0], bound=2e-9 * top_two[:, 1] + 2e-12,
    )  # fmt: skip


# "ordered" in one chunk: its second map's training turns the rounding of BLAS on
# other blocks of frames into other winner decisions, hence another (equally good) map.
@pytest.mark.parametrize(("variant", "chunk_frames"), [("pyramid", 150), ("ordered", 10**6)])
def test_chunked_fit_and_predict_equal_the_plain_pipeline(data, variant, chunk_frames):
    X, y = data.sequences, data.target
    chunked, plain = _fitted_pair(variant, chunk_frames, X, y)
    # BLAS rounds a block of frames differently from the whole: equal to rounding.
    assert_allclose(chunked.predict_proba(X), plain.predict_proba(X), rtol=1e-9, atol=1e-12)
    _assert_same_labels(chunked.predict(X), plain.predict(X), plain.predict_proba(X))


# n_parts=3: every frame's part from its chunk's sequences; fit_prior: class shares over chunks.
@pytest.mark.parametrize(("n_parts", "fit_prior"), [(1, False), (3, True)])
@pytest.mark.parametrize("chunk_frames", [1, 97, 10**6])  # 1 frame: a sequence a chunk
def test_streamed_likelihood_labelling_equals_the_plain_pipeline(
    data, chunk_frames, n_parts, fit_prior
):
    X, y = data.sequences[:-2], data.target[:-2]  # classes of unequal shares
    chunked, plain = _fitted_pair(
        "likelihood", chunk_frames, X, y, label__n_parts=n_parts, label__fit_prior=fit_prior
    )
    for attribute in ("unit_probabilities_", "class_log_prior_"):
        assert_allclose(getattr(chunked.named_steps["label"], attribute),
                        getattr(plain.named_steps["label"], attribute), rtol=1e-9)  # fmt: skip
    assert_allclose(chunked.decision_function(X), plain.decision_function(X), rtol=1e-9)
    assert_allclose(chunked.predict_proba(X), plain.predict_proba(X), rtol=1e-9, atol=1e-12)
    _assert_same_labels(chunked.predict(X), plain.predict(X), plain.predict_proba(X))


def test_streamed_likelihood_never_holds_the_activity_of_a_chunk(data, monkeypatch):
    # The labelling layer reads the map's activity block by block as the map computes it.
    X, y = data.sequences, data.target
    expected = Pipeline(_float64_model("likelihood").steps).fit(X, y).predict_proba(X)
    chunked = _float64_model("likelihood")

    def whole_activity(*args, **kwargs):
        raise AssertionError("the activity of all of a chunk's frames was computed")

    monkeypatch.setattr("sksom.maps._base.BaseMap._unit_responses", whole_activity)
    chunked.fit(X, y)
    assert_allclose(chunked.predict_proba(X), expected, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("variant", ["likelihood", "pyramid"])
@pytest.mark.parametrize("method", ["predict", "predict_proba", "decision_function", "score"])
def test_bad_input_names_its_sequence_in_the_whole_collection(data, variant, method):
    X, y = data.sequences, data.target
    bad = [s.copy() for s in X]
    bad[7][3] = 1e300  # sequence 7 lies in a later chunk than the first
    model = _float64_model(variant).set_params(chunk_frames=100)
    message = r"Sequence 7 has values beyond .* frame 3\b"
    with pytest.raises(ValueError, match=message):
        model.fit(bad, y)
    model.fit(X, y)
    with pytest.raises(ValueError, match=message):
        getattr(model, method)(bad, y) if method == "score" else getattr(model, method)(bad)


def test_only_the_map_gets_all_its_input_at_once(data, monkeypatch):
    # The link scaler and the projection are fitted from sums over chunks, not stacked frames.
    stacked_for = []
    stacked = SequencePipeline._stacked

    def recording(self, X, steps, dtype):
        stacked_for.append(dtype)
        return stacked(self, X, steps, dtype)

    monkeypatch.setattr(SequencePipeline, "_stacked", recording)
    model = make_action_pipeline(first_n_rows=6, first_n_columns=6, random_state=0)
    assert {"links", "project"} <= set(model.named_steps)
    model.set_params(chunk_frames=200).fit(data.sequences, data.target)
    assert stacked_for == [model.named_steps["first"].dtype]


def test_chunk_size_does_not_change_the_model(data):
    X, y = data.sequences, data.target
    fits = [_float64_model().set_params(chunk_frames=n).fit(X, y) for n in (1, 97, 10**6)]
    for other in fits[1:]:
        assert_allclose(
            other.named_steps["first"].weights_, fits[0].named_steps["first"].weights_,
            rtol=1e-9, atol=1e-12,
        )  # fmt: skip
        assert_allclose(other.decision_function(X), fits[0].decision_function(X), rtol=1e-9)


def test_float32_map_gives_the_float64_answers_to_rounding(data):
    X, y = data.sequences, data.target
    model64 = _float64_model().fit(X, y)
    model32 = make_action_pipeline(
        variant="pyramid", first_n_rows=6, first_n_columns=6, random_state=0
    ).fit(X, y)  # the default
    assert model32.named_steps["first"].weights_.dtype == np.float32
    assert_allclose(model32.named_steps["first"].weights_, model64.named_steps["first"].weights_,
                    rtol=1e-3, atol=1e-3)  # fmt: skip
    assert np.mean(model32.predict(X) == model64.predict(X)) >= 0.95


@pytest.mark.parametrize("dtype", ["float32", "float64"])
def test_padded_input_and_no_input_modified(data, dtype):
    X, y = data.sequences, data.target
    copies = [s.copy() for s in X]
    model = make_action_pipeline(
        variant="pyramid", first_n_rows=6, first_n_columns=6, random_state=0
    ).set_params(chunk_frames=100, first__dtype=dtype)
    model.fit(X, y)
    padded = pad_sequences(X)
    from_padded, from_list = model.predict_proba(padded), model.predict_proba(X)
    assert all(np.array_equal(a, b) for a, b in zip(X, copies))
    assert all(np.array_equal(a[: len(b)], b) for a, b in zip(padded, copies))
    if dtype == "float32":
        # The default map: float32's rounding of the expanded product, through a square root
        # near a unit, is not bounded tightly enough to compare answers; the float64 map is.
        return
    # Chunks of padded input hold other sequences than those of a list (T_max frames each):
    # BLAS rounds other blocks, in float64 (the module's float64 tolerance).
    assert_allclose(from_padded, from_list, rtol=1e-9, atol=1e-12)
    _assert_same_labels(model.predict(padded), model.predict(X), from_list)


def test_chunk_frames_is_validated(data):
    with pytest.raises(ValueError, match="chunk_frames"):
        make_action_pipeline().set_params(chunk_frames=0).fit(data.sequences, data.target)
