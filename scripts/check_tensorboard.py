#!/usr/bin/env python3
"""Reads a hisrl run's event files with the real TensorBoard and lists its scalar tags.

Usage: pip install tensorboard && python3 scripts/check_tensorboard.py out/train/runs/ppo-default

Exits non-zero when a tag that docs/learning.md requires is missing or the files do not parse.
"""
import sys

from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

REQUIRED = [
    "charts/episodic_return",
    "charts/episodic_length",
    "charts/SPS",
    "losses/policy_loss",
    "losses/value_loss",
    "losses/entropy",
    "losses/approx_kl",
    "losses/clipfrac",
    "losses/explained_variance",
    "eval/rms_acc_w",
    "eval/change_vs_uncontrolled",
    "eval/return",
]


def main() -> int:
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    acc = EventAccumulator(sys.argv[1], size_guidance={"scalars": 0})
    acc.Reload()
    tags = acc.Tags()["scalars"]
    for tag in sorted(tags):
        events = acc.Scalars(tag)
        last = events[-1]
        print(f"{tag:32s} {len(events):5d} points, last step {last.step:>9d}: {last.value:.6g}")
    missing = [t for t in REQUIRED if t not in tags]
    if missing:
        print("missing tags:", ", ".join(missing))
        return 1
    print(f"all {len(REQUIRED)} required tags present")
    return 0


if __name__ == "__main__":
    sys.exit(main())
