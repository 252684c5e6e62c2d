import numpy as np
import pytest

from sksom import datasets

# Two frames of one body, written out by hand in the published format: frame count, per
# frame the body count, ten body values, the joint count and 25 lines of 12 joint values.
_JOINT = "{x} {y} {z} 250.1 180.2 960.3 540.4 0.1 0.2 0.3 0.9 2"


def _hand_written_file(path):
    lines = ["2"]
    for frame in range(2):
        lines += ["1", "72057594037931691 0 1 1 1 1 0 -0.1 0.05 2", "25"]
        lines += [_JOINT.format(x=j / 10, y=frame, z=3.0 + j / 100) for j in range(25)]
    path.write_text("\n".join(lines) + "\n")
    return path


def _moving(n_frames, seed):
    rng = np.random.default_rng(seed)
    return np.cumsum(rng.normal(scale=0.05, size=(n_frames, 25, 3)), axis=0) + [0, 0, 3]


def _write_sample(folder, name, n_frames=6, seed=0):
    bodies = _moving(n_frames, seed)[:, None]
    datasets.write_ntu_skeleton(folder / f"{name}.skeleton", bodies)
    return bodies[:, 0]


def test_reads_the_coordinates_of_a_hand_written_file(tmp_path):
    skeletons, info = datasets.read_ntu_skeleton(_hand_written_file(tmp_path / "a.skeleton"),
                                        return_info=True)  # fmt: skip

    assert skeletons.shape == (2, 25, 3) and skeletons.dtype == np.float64
    np.testing.assert_allclose(skeletons[1, 4], [0.4, 1.0, 3.04])
    assert info == {"body_ids": ["72057594037931691"], "tracked_frames": [2], "n_bodies_seen": 1}


def test_write_then_read_round_trips_and_untracked_frames_are_zero(tmp_path):
    bodies = np.stack([_moving(7, 0), _moving(7, 1)], axis=1)
    bodies[2:4, 1] = 0.0  # the second body is not tracked in frames 2 and 3
    path = tmp_path / "S001C001P001R001A050.skeleton"
    datasets.write_ntu_skeleton(path, bodies)

    both = datasets.read_ntu_skeleton(path, n_bodies=2)

    assert both.shape == (7, 50, 3)
    by_slot = both.reshape(7, 2, 25, 3)
    firsts = [np.allclose(by_slot[:, 0], b) for b in (bodies[:, 0], bodies[:, 1])]
    assert sum(firsts) == 1  # each body lands whole in one slot
    assert not by_slot[2:4].reshape(2, -1).all(axis=1).any()  # some zeros in frames 2, 3


def test_the_main_actor_is_the_body_that_moves_most(tmp_path):
    still = np.broadcast_to(np.linspace(0, 1, 75).reshape(25, 3), (8, 25, 3))
    actor = _moving(8, 3)
    path = tmp_path / "x.skeleton"
    # The still body is listed first in every frame and tracked as long as the actor.
    datasets.write_ntu_skeleton(path, np.stack([still, actor], axis=1), body_ids=["still", "actor"])

    main, info = datasets.read_ntu_skeleton(path, return_info=True)
    pair = datasets.read_ntu_skeleton(path, n_bodies=2, return_info=True)[1]

    np.testing.assert_allclose(main, actor, atol=1e-6)
    assert info["body_ids"] == ["actor"]
    assert pair["body_ids"] == ["actor", "still"]


def test_more_bodies_asked_than_tracked_leaves_the_extra_slots_empty(tmp_path):
    path = tmp_path / "x.skeleton"
    datasets.write_ntu_skeleton(path, _moving(4, 0)[:, None])

    skeletons = datasets.read_ntu_skeleton(path, n_bodies=2)

    assert skeletons.shape == (4, 50, 3)
    assert not skeletons[:, 25:].any()


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda lines: lines[:40], r"ends"),
        (lambda lines: ["two", *lines[1:]], r"line 1: the number of frames must be a whole"),
        (lambda lines: lines[:3] + ["24"] + lines[4:], r"line 4: frame 0 has 24 joints"),
        (lambda lines: lines[:5] + ["0.1 0.2 zero 1 2 3 4 5 6 7 8 9"] + lines[6:],
         r"line 6: a joint line needs 12 numbers"),
        (lambda lines: lines[:5] + ["0.1 0.2"] + lines[6:], r"line 6: a joint line needs 12"),
        (lambda lines: lines[:2] + ["1 2 3"] + lines[3:], r"line 3: frame 0 needs a line of 10"),
    ],
)  # fmt: skip
def test_malformed_files_name_the_file_and_line(tmp_path, edit, message):
    path = _hand_written_file(tmp_path / "bad.skeleton")
    path.write_text("\n".join(edit(path.read_text().splitlines())) + "\n")

    with pytest.raises(ValueError, match=message) as error:
        datasets.read_ntu_skeleton(path)
    assert "bad.skeleton" in str(error.value)


def test_a_file_without_bodies_or_text_is_rejected_clearly(tmp_path):
    empty = tmp_path / "empty.skeleton"
    empty.write_text("3\n0\n0\n0\n")
    binary = tmp_path / "binary.skeleton"
    binary.write_bytes(b"\xff\xfe\x00\x81")

    with pytest.raises(ValueError, match="empty.skeleton: no body is tracked in any of its 3"):
        datasets.read_ntu_skeleton(empty)
    with pytest.raises(ValueError, match="binary.skeleton is not a text file"):
        datasets.read_ntu_skeleton(binary)


def test_parse_ntu_name_reads_every_field_and_rejects_other_names():
    assert datasets.parse_ntu_name("/data/S017C003P020R002A120.skeleton") == {
        "setup": 17, "camera": 3, "subject": 20, "replication": 2, "action": 120,
    }  # fmt: skip
    with pytest.raises(ValueError, match="not an NTU RGB"):
        datasets.parse_ntu_name("a01_s01_e01_skeleton3D.txt")


@pytest.fixture
def ntu_folder(tmp_path):
    names = [
        "S001C001P001R001A001", "S001C002P003R002A001", "S002C003P002R001A002",
        "S002C001P045R001A002", "S003C002P008R002A003",
    ]  # fmt: skip
    (tmp_path / "nested").mkdir()
    truth = {}
    for i, name in enumerate(names):
        truth[name] = _write_sample(tmp_path / ("nested" if i % 2 else ""), name, 5 + i, i)
    (tmp_path / "README.txt").write_text("not a sample")
    return tmp_path, truth


@pytest.mark.parametrize("benchmark", sorted(datasets.NTU_BENCHMARKS))
def test_benchmark_splits_follow_the_file_names(ntu_folder, benchmark):
    folder, _ = ntu_folder
    data = datasets.load_ntu_rgbd(folder, benchmark=benchmark)

    field, training = datasets.NTU_BENCHMARKS[benchmark]
    expected = [datasets.parse_ntu_name(i)[field] in training for i in data.ids]
    assert data.train.tolist() == expected
    assert data.train.any() and not data.train.all()


def test_published_training_sets():
    assert len(datasets.NTU_BENCHMARKS["cross-subject"][1]) == 20
    assert len(datasets.NTU_BENCHMARKS["cross-subject-120"][1]) == 53
    assert (
        datasets.NTU_BENCHMARKS["cross-subject"][1]
        < datasets.NTU_BENCHMARKS["cross-subject-120"][1]
    )
    assert datasets.NTU_BENCHMARKS["cross-view"][1] == {2, 3}


def test_lazy_and_eager_loads_agree_and_read_the_right_files(ntu_folder):
    folder, truth = ntu_folder
    lazy = datasets.load_ntu_rgbd(folder)
    eager = datasets.load_ntu_rgbd(folder, lazy=False)

    assert isinstance(lazy.sequences, datasets.NTUSkeletons) and isinstance(eager.sequences, list)
    assert lazy.ids.tolist() == sorted(truth) == eager.ids.tolist()
    for name, seq, read in zip(lazy.ids, lazy.sequences, eager.sequences):
        np.testing.assert_allclose(seq, truth[name], atol=1e-6)
        np.testing.assert_array_equal(seq, read)
    assert lazy.target.tolist() == [1, 1, 2, 2, 3]
    assert lazy.layout.name == "kinect_v2" and lazy.frame_rate == 30.0


def test_lazy_sequences_select_by_mask_slice_and_index(ntu_folder):
    folder, _ = ntu_folder
    data = datasets.load_ntu_rgbd(folder)

    train = data.sequences[data.train]
    assert isinstance(train, datasets.NTUSkeletons) and len(train) == int(data.train.sum())
    assert [len(s) for s in data.sequences[1:3]] == [len(data.sequences[1]), len(data.sequences[2])]
    assert [len(s) for s in data.sequences[[4, 0]]] == [9, 5]


def test_actions_and_exclude_filter_the_samples(ntu_folder):
    folder, _ = ntu_folder
    data = datasets.load_ntu_rgbd(folder, actions=[2, 3], exclude=["S002C003P002R001A002.skeleton"])

    assert data.ids.tolist() == ["S002C001P045R001A002", "S003C002P008R002A003"]
    with pytest.raises(ValueError, match="matches actions"):
        datasets.load_ntu_rgbd(folder, actions=[99])


def test_eager_load_skips_files_without_bodies_and_says_so(ntu_folder):
    folder, _ = ntu_folder
    (folder / "S001C001P002R001A001.skeleton").write_text("2\n0\n0\n")

    data = datasets.load_ntu_rgbd(folder, lazy=False)

    assert data.skipped == [("S001C001P002R001A001", "no body is tracked")]
    assert len(data.sequences) == len(data.ids) == 5
    names = [name for name, _, _ in datasets.iter_ntu_rgbd(folder)]
    assert "S001C001P002R001A001" not in names and len(names) == 5


def test_loaded_sequences_feed_a_pipeline_under_the_kinect_v2_layout(ntu_folder):
    from sksom.pipelines import make_svm_baseline

    folder, _ = ntu_folder
    data = datasets.load_ntu_rgbd(folder, lazy=False)
    model = make_svm_baseline(layout=data.layout, kernel="linear", C=1.0)

    assert model.fit(data.sequences, data.target).predict(data.sequences).shape == (5,)


def test_write_rejects_arrays_of_the_wrong_shape(tmp_path):
    with pytest.raises(ValueError, match=r"shape \(n_frames, n_bodies, 25, 3\)"):
        datasets.write_ntu_skeleton(tmp_path / "x.skeleton", np.zeros((4, 25, 3)))
