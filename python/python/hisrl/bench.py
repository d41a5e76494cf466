"""``python -m hisrl.bench``: throughput from Python against the same envs stepped in Rust.

Prints steps/s of (1) the native vector env stepped from Python and the Rust ``VecEnv``
alone, same env, size and threads, and (2) one ``SuspensionEnv`` stepped from Python and one
Rust env, with the per-step overhead that Python adds.
"""

import argparse
import json
import os
import time

import numpy as np

from hisrl._native import rust_single_steps_per_second, rust_vector_steps_per_second
from hisrl.env import SuspensionEnv
from hisrl.vector import SuspensionVectorEnv


def python_vector_steps_per_second(env_id: str, num_envs: int, threads: int, seconds: float) -> float:
    """Steps/s of ``SuspensionVectorEnv`` stepped from Python with zero actions."""
    venv = SuspensionVectorEnv(env_id, num_envs, threads=threads)
    venv.reset(seed=0)
    actions = venv.action_space.sample() * 0.0
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        venv.step(actions)
        steps += num_envs
    return steps / (time.perf_counter() - start)


def python_single_steps_per_second(env_id: str, seconds: float) -> float:
    """Steps/s of one ``SuspensionEnv`` stepped from Python with zero actions."""
    env = SuspensionEnv(env_id)
    env.reset(seed=0)
    action = env.action_space.sample() * 0.0
    steps, start = 0, time.perf_counter()
    while time.perf_counter() - start < seconds:
        _, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            env.reset()
        steps += 1
    return steps / (time.perf_counter() - start)


def main() -> None:
    """Runs the figures and prints a table (or JSON with ``--json``)."""
    parser = argparse.ArgumentParser(prog="python -m hisrl.bench", description=__doc__)
    parser.add_argument("--env", default="HisClassic-Active-v0", help="environment id")
    parser.add_argument("--num-envs", type=int, default=64, help="vector env size")
    parser.add_argument("--threads", type=int, default=os.cpu_count() or 1, help="threads")
    parser.add_argument("--seconds", type=float, default=2.0, help="seconds per figure")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args()
    if args.num_envs < 1 or args.threads < 1 or not args.seconds > 0:
        parser.error("--num-envs and --threads must be >= 1 and --seconds > 0")
    rust_vec = rust_vector_steps_per_second(args.env, args.num_envs, args.threads, args.seconds)
    py_vec = python_vector_steps_per_second(args.env, args.num_envs, args.threads, args.seconds)
    rust_one = rust_single_steps_per_second(args.env, args.seconds)
    py_one = python_single_steps_per_second(args.env, args.seconds)
    figures = {
        "env": args.env,
        "num_envs": args.num_envs,
        "threads": args.threads,
        "rust_vector_steps_per_s": rust_vec,
        "python_vector_steps_per_s": py_vec,
        "vector_ratio": py_vec / rust_vec,
        "rust_single_steps_per_s": rust_one,
        "python_single_steps_per_s": py_one,
        "python_overhead_us_per_step": 1e6 * (1.0 / py_one - 1.0 / rust_one),
    }
    if args.json:
        print(json.dumps(figures))
        return
    print(f"{args.env}, {args.num_envs} envs on {args.threads} threads:")
    print(f"  Rust VecEnv                      {rust_vec:12.0f} steps/s")
    print(f"  SuspensionVectorEnv from Python     {py_vec:12.0f} steps/s ({py_vec / rust_vec:.2f}x)")
    print(f"  one Rust env                     {rust_one:12.0f} steps/s")
    print(f"  one SuspensionEnv from Python       {py_one:12.0f} steps/s")
    print(f"  Python overhead per single step  {figures['python_overhead_us_per_step']:12.1f} us")


if __name__ == "__main__":
    main()
