"""Ray RLlib PPO on a hisrl environment: two env runners here, or a Ray cluster unchanged.

Locally ``ray.init()`` starts a Ray instance on this machine. On a cluster, start the head
(``ray start --head``) and each worker (``ray start --address=<head-ip>:6379``) and run this
script with ``RAY_ADDRESS=<head-ip>:6379`` set: ``ray.init()`` then joins the cluster and the
env runners spread over its nodes. Opt-in: needs ``ray[rllib]`` in its own venv (it pins its
own gymnasium; ``scripts/python-rllib`` sets one up and runs this).

    python python/examples/rllib_ppo.py --iterations 2 --env-runners 2
"""

import argparse

import ray
from ray.rllib.algorithms.ppo import PPOConfig

import hisrl.rllib


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--env", default="Passive-Active-v0")
    parser.add_argument("--iterations", type=int, default=2)
    parser.add_argument("--env-runners", type=int, default=2)
    parser.add_argument("--envs-per-runner", type=int, default=4)
    parser.add_argument(
        "--episode-seconds", type=float, default=None, help="shorter episodes (default: the env's 10 s)"
    )
    args = parser.parse_args()

    ray.init()  # joins the cluster of RAY_ADDRESS when it is set
    name = hisrl.rllib.register()
    env_config = {"env_id": args.env}
    if args.episode_seconds is not None:
        env_config["episode__seconds"] = args.episode_seconds
    config = (
        PPOConfig()
        .environment(name, env_config=env_config)
        .env_runners(
            num_env_runners=args.env_runners,
            num_envs_per_env_runner=args.envs_per_runner,
            rollout_fragment_length=256,
        )
        .training(train_batch_size_per_learner=args.env_runners * args.envs_per_runner * 256)
    )
    algo = config.build_algo()
    for i in range(args.iterations):
        result = algo.train()
        runners = result.get("env_runners", {})
        print(
            f"iteration {i + 1}: env steps sampled {runners.get('num_env_steps_sampled_lifetime')}, "
            f"mean episode return {runners.get('episode_return_mean')}"
        )
    algo.stop()
    ray.shutdown()


if __name__ == "__main__":
    main()
