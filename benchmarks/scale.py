"""Scale of the default hierarchy in one process: speed, peak memory and accuracy from 10^4 frames.

The default hierarchy (``make_action_pipeline(random_state=0)``; ``--variant
pyramid`` for the variant before it; option "former default" for its float64
map on every frame of all features) with one or more speed options
(``--option``), fitted on ``--sizes`` generated frames (default 10^4, 10^5,
10^6; ``make_skeleton_actions``, 10 subjects, cached on disk), each row in a
process of its own so that its peak RSS is its own. Fit and predict
throughput (predict on the training sequences), peak RSS of the fit (the
process's resident memory at its highest from the fit's start, interpreter
and data included) beside the raw input's size (float64 coordinates), the
first map's quantization error and the accuracy on 4 other generated
subjects. Fit times exclude numba's compilation (a warm-up fit on a few
sequences first). The machine's 2 cores are usually shared: compare rows of
one run.

Rows are also appended to ``--output``/rows.jsonl; the log-log figure of time
and peak memory against frames (``scale.png``) is drawn from all rows there,
those of ``benchmarks.scale_cluster`` included, so runs of different sizes add
up to one figure::

    python -m benchmarks.scale                     # figure in ./sksom-output/scale
    python -m benchmarks.scale --sizes 10000 --output /tmp/scale

Generated data are cached under ``$TMPDIR/sksom_scale`` (``--cache``); the
package writes nothing into its own folders.
"""

import argparse

from ._common import in_fresh_process, rss_mb
from ._scale import (
    add_arguments,
    figure,
    generated,
    make_model,
    quality,
    report_row,
    timed_fit_predict,
    unseen_subjects,
)

LOCAL_LIMIT = 2_000_000  # frames; beyond, a local fit needs more than the 6 GB a process may take


def run_size(cache, n_frames, option, variant):
    """One fit at one size in this process: its measurements."""
    sequences, target = generated(cache, n_frames)
    test_sequences, test_target = unseen_subjects()
    make_model(option, variant).fit(test_sequences[:40], test_target[:40])  # numba compiles
    rss_before = rss_mb()
    model = make_model(option, variant)
    fit_s, rss_fit, predict_s = timed_fit_predict(model, sequences, target)
    frames = sum(len(s) for s in sequences)
    return {
        "where": "local", "frames": frames, "sequences": len(sequences), "option": option,
        "fit_s": fit_s, "predict_s": predict_s, "rss_before": rss_before, "rss_fit": rss_fit,
        "input_mb": frames * 60 * 8 / 2**20, **quality(model, test_sequences, test_target),
    }  # fmt: skip


def sizes_table(cache, sizes, options, output, variant):
    print(
        f"Default hierarchy (variant={variant!r}) on generated skeletons (10 subjects); accuracy "
        "on 4 other subjects; peak RSS of the fit (fresh process per row, interpreter included)\n"
    )
    print(
        "| frames | sequences | option | fit s | fit frames/s | predict frames/s "
        "| input MB | RSS before fit MB | peak RSS MB | peak / input | QE | accuracy |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n_frames in sizes:
        if n_frames > LOCAL_LIMIT:
            print(f"| {n_frames:,} | | {', '.join(options)} | skipped: a local fit of this size "
                  "needs more memory than one process may take here (6 GB) | | | | | | | | |")  # fmt: skip
            continue
        # Generated (and cached) here, so that the measured processes only read the data.
        generated(cache, n_frames)
        for option in options:
            r = in_fresh_process(run_size, cache, n_frames, option, variant)
            memory = (f"{r['rss_before']:.0f}", f"{r['rss_fit']:.0f}",
                      f"{r['rss_fit'] / r['input_mb']:.1f}")  # fmt: skip
            report_row(output, variant, r, f"{r['sequences']:,}", r["frames"], memory)
    figure(output)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    add_arguments(parser, output=True)
    args = parser.parse_args(argv)
    sizes_table(args.cache, args.sizes, args.option or ["default"], args.output, args.variant)


if __name__ == "__main__":
    main()
