"""Stable-Baselines3 PPO on hisrl's native vector env, then a comparison on test roads.

Runs SB3's own env checker on ``hisrl.SuspensionEnv``, trains PPO (MLP policy) on
``hisrl.sb3.VecEnv`` with ``VecMonitor`` and ``VecNormalize``, and evaluates the
deterministic policy against the uncontrolled car (zero force) on the test roads
(``hisrl.TEST_SEEDS``, never used for training or tuning), with paired bootstrap 95 %
intervals. Opt-in: needs torch and stable-baselines3 (``scripts/python-sb3`` sets up a venv
and runs this).

    python python/examples/sb3_ppo.py --steps 500000
"""

import argparse
import json
import time

import numpy as np
from stable_baselines3 import PPO
from stable_baselines3.common.env_checker import check_env
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

import hisrl
from hisrl.sb3 import VecEnv

# the recipe of train/configs/ppo-passive.toml: travel weighted 4000
OVERRIDES = ["reward.w_travel=4000"]
METRICS = ["rms_acc_w", "rms_roll_acc_w", "max_travel", "rms_tyre_dyn"]
"""Compared with paired intervals (the uncontrolled car spends no actuator energy)."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="Passive-Active-v0")
    parser.add_argument("--steps", type=int, default=500_000, help="training steps")
    parser.add_argument("--num-envs", type=int, default=16)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--episodes", type=int, default=10, help="evaluation roads")
    parser.add_argument(
        "--validation",
        action="store_true",
        help="evaluate on validation roads (for tuning) instead of the test roads",
    )
    args = parser.parse_args()

    check_env(hisrl.SuspensionEnv(args.env, OVERRIDES))
    print("SB3 check_env: passed")

    raw = VecEnv(args.env, num_envs=args.num_envs, overrides=OVERRIDES)
    # VecMonitor fills info["episode"] for SB3's logger; ours stays in info["episode_metrics"]
    venv = VecNormalize(VecMonitor(raw), norm_obs=True, norm_reward=True, gamma=0.99)
    venv.seed(args.seed)
    model = PPO(
        "MlpPolicy",
        venv,
        n_steps=128,
        batch_size=512,
        n_epochs=4,
        learning_rate=1e-3,
        gamma=0.99,
        gae_lambda=0.95,
        max_grad_norm=0.5,
        policy_kwargs={"log_std_init": -1.0, "net_arch": [64, 64]},
        seed=args.seed,
        device="cpu",
        verbose=0,
    )
    start = time.perf_counter()
    model.learn(total_timesteps=args.steps)
    seconds = time.perf_counter() - start
    sps = args.steps / seconds
    print(f"trained {args.steps} steps in {seconds:.0f} s: {sps:.0f} steps/s")

    venv.training = False

    def learned(obs: np.ndarray) -> np.ndarray:
        return model.predict(venv.normalize_obs(obs), deterministic=True)[0]

    first, roads = (
        (hisrl.VALIDATION_SEEDS[0], "validation") if args.validation else (hisrl.TEST_SEEDS[0], "test")
    )
    ours = hisrl.evaluate(args.env, learned, args.episodes, first, OVERRIDES)
    base = hisrl.evaluate(args.env, None, args.episodes, first, OVERRIDES)
    report = {
        "env": args.env,
        "steps": args.steps,
        "steps_per_s": sps,
        "roads": roads,
        "episodes": args.episodes,
        "first_seed": first,
        "energy_j": float(np.mean([e["metrics"]["energy_j"] for e in ours])),
    }
    print(f"on {args.episodes} {roads} roads (seeds {first}…), SB3 PPO vs the uncontrolled car:")
    for name in METRICS:
        a = [e["metrics"][name] for e in ours]
        b = [e["metrics"][name] for e in base]
        change = hisrl.paired_change(a, b, seed=first)
        report[name] = {"sb3": float(np.mean(a)), "uncontrolled": float(np.mean(b)), **change}
        print(
            f"  {name:16} {np.mean(a):10.4f} vs {np.mean(b):10.4f}: "
            f"{100 * change['change']:+6.1f} % [{100 * change['low']:+.1f}, {100 * change['high']:+.1f}]"
        )
    print(f"  actuator energy  {report['energy_j']:10.1f} J per episode")
    print(json.dumps(report))


if __name__ == "__main__":
    main()
