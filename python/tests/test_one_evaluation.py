"""One held-out evaluation from the outside: a short ``hisrl train`` run as a process, its
checkpoint then evaluated by ``hisrl.evaluate`` from Python and by ``hisrl eval`` as a process.
On the trainer's validation roads the three (its log ``scalars.csv`` among them) give the same
``rms_acc_w`` to the bit; on the test roads Python gives the means and intervals of ``hisrl
eval`` and of the comparison ``hisrl train`` ends with.

The command line is the release build of the workspace (``cargo build --release``, or the
``cargo test --workspace --release`` that CI runs before these tests) in ``$CARGO_TARGET_DIR``,
or the binary named by ``$HISRL_BIN``."""

import json
import os
import subprocess
from pathlib import Path
from typing import Any

import pytest

import hisrl

TRAIN = [
    "train",
    "--set",
    "name=tiny",
    "--set",
    "env.id='Passive-Active-v0'",
    "--set",
    "env.set=['episode.seconds=1']",
    "--set",
    "env.num_envs=2",
    "--set",
    "ppo.rollout_steps=32",
    "--set",
    "ppo.minibatch_size=32",
    "--set",
    "ppo.total_steps=128",
    "--set",
    "network.actor_hidden=[8]",
    "--set",
    "ppo.critic_hidden=[8]",
    "--set",
    "eval.episodes=3",
    "--compare-episodes",
    "3",
]
"""The short PPO run on the passive car: 2 updates, validation and final comparison on 3
roads each."""


def hisrl_bin() -> Path:
    """The ``hisrl`` binary; a test fails (under CI) or is skipped (elsewhere) without one."""
    named = os.environ.get("HISRL_BIN")
    target = os.environ.get("CARGO_TARGET_DIR", str(Path.home() / ".cache" / "hisrl-target"))
    path = Path(named) if named else Path(target) / "release" / "hisrl"
    if not path.is_file():
        why = f"no hisrl binary at {path}: build it with `cargo build --release` or set HISRL_BIN"
        if os.environ.get("CI"):
            pytest.fail(why)
        pytest.skip(why)
    return path


def hisrl_json(cwd: Path, *args: str) -> Any:
    """``hisrl args… --json`` run in ``cwd``: its stdout parsed (the failure's stderr shown)."""
    done = subprocess.run([str(hisrl_bin()), *args, "--json"], cwd=cwd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


def last_scalar(csv: str, tag: str) -> float:
    """The last value of ``tag`` in a run's ``scalars.csv`` (``step,tag,value`` rows)."""
    values = [float(row.split(",")[2]) for row in csv.splitlines() if row.split(",")[1:2] == [tag]]
    assert values, f"no {tag} in scalars.csv"
    return values[-1]


def test_python_the_trainer_s_log_and_eval_give_one_figure_for_one_policy_on_one_set_of_roads(
    tmp_path: Path,
) -> None:
    trained = hisrl_json(tmp_path, *TRAIN, "--out", "out")
    run = tmp_path / "out" / "checkpoints" / "tiny"
    policy = hisrl.Policy.load(run)
    label = "policy:tiny"

    # the validation roads: the trainer's log against Python and eval
    validation = trained["validation"]
    seed, episodes = validation["first_seed"], validation["episodes"]
    csv = (tmp_path / "out" / "runs" / "tiny" / "scalars.csv").read_text()
    logged = last_scalar(csv, "eval/rms_acc_w")
    assert logged > 0.0 and validation["rms_acc_w"] == logged
    ours = hisrl.evaluate(policy.env_id, policy.act, episodes, first_seed=seed, overrides=policy.env_overrides)
    values = [e["metrics"]["rms_acc_w"] for e in ours]
    assert hisrl.bootstrap(values)["mean"] == logged
    theirs = hisrl_json(
        tmp_path, "eval", "--checkpoint", str(run), "--episodes", str(episodes), "--seed", str(seed), "--out", "ev"
    )
    assert theirs["metrics"]["rms_acc_w"]["mean"] == logged

    # the test roads: Python against eval and the comparison train ended with
    final = trained["compare"]
    theirs = hisrl_json(tmp_path, "eval", "--checkpoint", str(run), "--episodes", "3", "--out", "et")
    assert final["seeds"] == theirs["seeds"] and final["seeds"][0] == hisrl.TEST_SEEDS[0]
    ours = hisrl.evaluate(policy.env_id, policy.act, 3, overrides=policy.env_overrides)
    base = hisrl.evaluate(policy.env_id, None, 3, overrides=policy.env_overrides)
    for name in ["rms_acc_w", "rms_roll_acc_w", "rms_travel_l", "rms_tyre_dyn"]:
        a = [e["metrics"][name] for e in ours]
        b = [e["metrics"][name] for e in base]
        got = hisrl.bootstrap(a)
        for stat in [final["controllers"][label][name], theirs["metrics"][name]]:
            assert [got["mean"], [got["low"], got["high"]]] == [stat["mean"], stat["ci95"]], name
        change = hisrl.paired_change(a, b)
        for stat in [final["change_vs_uncontrolled"][label][name], theirs["change_vs_uncontrolled"][name]]:
            assert [change["change"], [change["low"], change["high"]]] == [stat["mean"], stat["ci95"]], name
    # other roads, another figure
    assert theirs["metrics"]["rms_acc_w"]["mean"] != logged
