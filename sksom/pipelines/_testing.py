"""A small hierarchy for the tests: the behaviour under test, at test speed."""

from ._hierarchy import make_action_pipeline


def small_action_pipeline(first_size=6, second_size=5, **options):
    """The ordered-vector hierarchy on square maps of ``first_size`` and ``second_size`` units a side.

    Other ``options`` go to :func:`make_action_pipeline`; ``random_state`` is 0
    unless given.
    """
    options.setdefault("random_state", 0)
    return make_action_pipeline(
        variant="ordered",
        first_n_rows=first_size,
        first_n_columns=first_size,
        second_n_rows=second_size,
        second_n_columns=second_size,
        **options,
    )
