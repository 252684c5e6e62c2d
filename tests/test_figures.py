"""The command's figures are saved whole: nothing is cut at the image's edges."""

import numpy as np
import pytest

from sksom.cli._jobs import save_figure


def _touches_the_edges(path):
    import matplotlib.image

    image = matplotlib.image.imread(path)[..., :3]
    edges = np.concatenate([image[0], image[-1], image[:, 0], image[:, -1]])
    return bool((edges < 0.9).any())


def _map_with_a_legend_outside():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # As plot_class_hits draws: an equal-aspect grid and a long legend right of the axes.
    fig, ax = plt.subplots(figsize=(8, 7), layout="constrained")
    for k in range(20):
        ax.scatter([k], [k], label=f"{k + 1} a long action name")
    ax.set_aspect("equal")
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), fontsize="x-small")
    return fig


def test_a_legend_outside_the_axes_is_kept(tmp_path):
    pytest.importorskip("matplotlib")
    fig = _map_with_a_legend_outside()
    fig.savefig(tmp_path / "plain.png", dpi=110)
    save_figure(fig, tmp_path / "whole.png")
    assert _touches_the_edges(tmp_path / "plain.png")  # the clipping this guards against
    assert not _touches_the_edges(tmp_path / "whole.png")


# -- every figure is readable at a glance: aspect, size, titles, labelled bars and keys -----


def _colorbars(fig):
    return [ax._colorbar for ax in fig.axes if hasattr(ax, "_colorbar")]


def _check_readable(fig, path):
    """Saved whole, at most 3:1 and 2400 px a side; every plot titled with labelled axes,
    every colour bar labelled, every key with named entries."""
    import matplotlib.image

    save_figure(fig, path)
    height, width = matplotlib.image.imread(path).shape[:2]
    assert max(width, height) / min(width, height) <= 3.0, (width, height)
    assert max(width, height) <= 2400, (width, height)
    bars = _colorbars(fig)
    for bar in bars:
        assert bar.ax.get_ylabel() or bar.ax.get_xlabel(), "a colour bar without a label"
    for ax in fig.axes:
        if ax in [bar.ax for bar in bars]:
            continue
        assert ax.get_title(), "a plot without a title"
        assert ax.get_xlabel(), "an x axis without a label"
        named_rows = all(
            t.get_text() and not t.get_text()[0].isdigit() for t in ax.get_yticklabels()
        )
        assert ax.get_ylabel() or named_rows, "a y axis without a label or named rows"
        legend = ax.get_legend()
        if legend is not None:
            assert all(t.get_text() for t in legend.get_texts())


@pytest.fixture(scope="module")
def matplotlib_agg():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    yield plt
    plt.close("all")


def _results(n_models, n_classes, seed=0):
    from sksom.evaluation import ModelResult

    rng = np.random.default_rng(seed)
    results = []
    for k in range(n_models):
        confusion = rng.integers(0, 3, size=(n_classes, n_classes)) + np.diag(
            rng.integers(0, 12, n_classes)
        )
        results.append(ModelResult(f"a model with a long name, number {k}", accuracy=np.array([0.5]),
                                   labels=np.arange(1, n_classes + 1), confusion=confusion))  # fmt: skip
    return results


@pytest.mark.parametrize("n_models, n_classes", [(1, 8), (6, 20), (2, 3)])
def test_per_class_accuracy_is_readable(matplotlib_agg, tmp_path, n_models, n_classes):
    from sksom.datasets import MSR_ACTION_NAMES
    from sksom.evaluation import plot_per_class_accuracy

    results = _results(n_models, n_classes)
    ax = plot_per_class_accuracy(results, action_names=MSR_ACTION_NAMES)
    _check_readable(ax.figure, tmp_path / "per_class.png")
    assert ax.images[0].get_array().shape == (n_classes, n_models)  # models side by side
    assert len(_colorbars(ax.figure)) == 1


def test_confusion_matrix_is_readable(matplotlib_agg, tmp_path):
    from sksom.datasets import MSR_ACTION_NAMES
    from sksom.evaluation import plot_confusion_matrix

    ax = plot_confusion_matrix(_results(1, 20)[0], action_names=MSR_ACTION_NAMES)
    _check_readable(ax.figure, tmp_path / "confusion.png")
    assert _colorbars(ax.figure)[0].ax.get_ylabel() == "fraction of the true class"


def test_stream_figure_is_readable_and_keys_every_action(matplotlib_agg, tmp_path):
    from sksom.datasets import MSR_ACTION_NAMES
    from sksom.evaluation import plot_stream_segments

    rng = np.random.default_rng(0)
    true = np.repeat(rng.choice([-1, 1, 5, 13, 16], size=60), rng.integers(5, 60, size=60))
    recognised = np.roll(true, 7)
    ax = plot_stream_segments({"true": true, "recognised": recognised}, frame_rate=15,
                              action_names=MSR_ACTION_NAMES)  # fmt: skip
    _check_readable(ax.figure, tmp_path / "stream.png")
    keys = [t.get_text() for t in ax.get_legend().get_texts()]
    assert keys == ["1 high arm wave", "5 forward punch", "13 bend", "16 jogging", "no action"]
    assert ax.get_xlim()[1] == pytest.approx(len(true) / 15)  # seconds
    # One bar per run of an action in each row, none for "no action".
    bars = [len(collection.get_paths()) for collection in ax.collections]
    runs = [int(np.sum((row[1:] != row[:-1]) & (row[1:] != -1)) + (row[0] != -1))
            for row in (true, recognised)]  # fmt: skip
    assert bars == runs


@pytest.fixture(scope="module")
def fitted_hierarchy():
    from sksom.datasets import make_skeleton_actions
    from sksom.pipelines import make_action_pipeline

    data = make_skeleton_actions(n_subjects=2, n_repetitions=1, actions="AS1", random_state=0)
    model = make_action_pipeline(variant="ordered", first_n_rows=10, first_n_columns=12,
                                 second_n_rows=6, second_n_columns=6, random_state=0)  # fmt: skip
    return model.fit(data.sequences, data.target), data


def test_map_figures_are_readable(matplotlib_agg, tmp_path, fitted_hierarchy):
    from sksom.evaluation import plot_class_hits, plot_trajectory

    model, data = fitted_hierarchy
    ax = plot_trajectory(model, data.sequences[0], title="hammer")
    _check_readable(ax.figure, tmp_path / "trajectory.png")
    labels = sorted(bar.ax.get_ylabel() for bar in _colorbars(ax.figure))
    assert labels == ["U-matrix (mean distance to neighbours)", "frame (time along the path)"]
    assert "smoothed over 5 frames" in ax.get_title() and "hammer" in ax.get_title()
    ax = plot_class_hits(model, data.sequences, data.target, action_names=data.action_names)
    _check_readable(ax.figure, tmp_path / "class_hits.png")


def test_the_smoothed_path_is_a_moving_average():
    from sksom.evaluation._maps import _smoothed

    path = np.array([[0, 0], [0, 6], [3, 3], [9, 0]])
    smoothed = _smoothed(path, 3)
    np.testing.assert_allclose(smoothed[1], path[:3].mean(axis=0))
    np.testing.assert_allclose(smoothed[0], path[:2].mean(axis=0))  # shorter at the ends
    np.testing.assert_allclose(smoothed[-1], path[-2:].mean(axis=0))
    np.testing.assert_array_equal(_smoothed(path, 1), path)


def test_every_figure_the_commands_write_is_readable(matplotlib_agg, tmp_path, monkeypatch):
    """The #27 target 'figures with an axis, bar or key unlabelled, or aspect beyond 3:1: 0',
    on the figures as the commands draw them (their own sizes and axes), on generated data."""
    from sksom.cli import _jobs, _stream, main

    checked = []

    def check_then_save(fig, path):
        _check_readable(fig, tmp_path / "checked.png")
        checked.append(path.name)
        return save_figure(fig, path)

    monkeypatch.setattr(_jobs, "save_figure", check_then_save)  # every command saves with it
    monkeypatch.setattr(_stream, "_TRAIN_SUBJECTS", 2)  # a small stream model
    monkeypatch.chdir(tmp_path)
    small = ["--n-subjects", "4", "--subset", "AS1"]
    assert main(["evaluate", *small]) == 0
    assert main(["compare", *small]) == 0
    assert main(["stream", "--speed", "0", "--actions", "1", "16", "--idle", "3", "3"]) == 0
    assert checked == ["first_layer_trajectory.png", "confusion_matrix.png",
                       "per_class_accuracy.png", "stream_segments.png"]  # fmt: skip
