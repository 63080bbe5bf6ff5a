"""How long the paper's run takes through mj_ilc.run, beside the command line's whole process.

    python python/bench/run_speed.py [--repeats N] [--bin target/release/mj_ilc]

Prints the median wall-clock time of each way of making the paper's run (20 iterations of 4 s
at 1 ms on the two-link arm), and each one's ratio to the command line's process:

- the command line, the whole process (`mj_ilc --out DIR`: the run, summary.json, the traces,
  the figures, index.html);
- the same without the figures (`--no-plots`);
- `mj_ilc.run(mj_ilc.Scenario())` in this process (the run and its figures in memory);
- the same with law (17) written in numpy as `law=` (one Python call per iteration);
- the same followed by `Result.write(DIR)` (the command line's files, figures included);
- a fresh Python process that imports mj_ilc and makes the run.
"""

import argparse
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import mj_ilc

REPO = pathlib.Path(__file__).resolve().parents[2]


class Law17:
    """Law (17) of the paper's scenario (η = 3, σ = 120), in numpy."""

    def update(self, k, e, de, dhat):
        return dhat + 3.0 * (de + 120.0 * e)


def median_seconds(action, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        action()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--bin", default=str(REPO / "target" / "release" / "mj_ilc"))
    args = parser.parse_args()
    if not pathlib.Path(args.bin).is_file():
        sys.exit(f"error: {args.bin}: no mj_ilc binary; build it with cargo build --release")
    with tempfile.TemporaryDirectory() as tmp:
        out = pathlib.Path(tmp)

        def cli(*flags):
            return lambda: subprocess.run(
                [args.bin, "--out", str(out / "cli"), *flags],
                check=True,
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )

        scenario = mj_ilc.Scenario()
        rows = [
            ("mj_ilc (the command line's process)", cli()),
            ("mj_ilc --no-plots", cli("--no-plots")),
            ("mj_ilc.run(Scenario())", lambda: mj_ilc.run(scenario)),
            ("mj_ilc.run(Scenario(), law=Law17())", lambda: mj_ilc.run(scenario, law=Law17())),
            ("mj_ilc.run(Scenario()).write(DIR)", lambda: mj_ilc.run(scenario).write(out / "py")),
            (
                "python -c 'import mj_ilc; mj_ilc.run(...)'",
                lambda: subprocess.run(
                    [sys.executable, "-c", "import mj_ilc; mj_ilc.run(mj_ilc.Scenario())"],
                    check=True,
                ),
            ),
        ]
        # One of each first: the files and the library are in the page cache for every timing.
        for _, action in rows:
            action()
        measured = [(name, median_seconds(action, args.repeats)) for name, action in rows]
    reference = measured[0][1]
    print(f"the paper's run, median of {args.repeats}, MuJoCo {mj_ilc.MUJOCO_VERSION}")
    print(f"{'how':<45} {'seconds':>9} {'× the command line':>19}")
    for name, seconds in measured:
        print(f"{name:<45} {seconds:>9.3f} {seconds / reference:>19.3f}")


if __name__ == "__main__":
    main()
