"""``Policy.to_onnx``: the ONNX checker accepts the model and onnxruntime gives ``Policy.act`` to
1e-5 on 1000 observations, for the shipped mirror-symmetric, zero-at-rest policy and for
random policies of other envs (skipped without ``onnx`` and ``onnxruntime``;
``scripts/python-tests`` installs both)."""

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

onnx = pytest.importorskip("onnx")
ort = pytest.importorskip("onnxruntime")

import hisrl  # noqa: E402

SHIPPED = Path(__file__).resolve().parents[2] / "checkpoints" / "ppo-default"


def random_policy(env_id: str, path: Path, seed: int = 0) -> Path:
    """An untrained policy file for ``env_id``: random weights, normaliser and action scaling,
    no mirror."""
    env = hisrl.SuspensionEnv(env_id)
    d, a = env.observation_space.shape[0], env.action_space.shape[0]
    rng = np.random.default_rng(seed)
    widths = [d, 32, 4 * -(-a // 4)]

    def matrix(n_in: int, n_out: int) -> list[list[float]]:
        return rng.normal(0.0, 0.4, (n_in // 4, n_out // 4)).tolist()

    layers = [
        {
            "d_input": n_in,
            "d_output": n_out,
            **{c: matrix(n_in, n_out) for c in "rijk"},
            "bias": rng.uniform(-0.3, 0.3, n_out).tolist(),
        }
        for n_in, n_out in zip(widths, widths[1:])
    ]
    file = {
        "format": "hisrl-policy",
        "version": 1,
        "env_id": env_id,
        "env_config_hash": "0",
        "obs_dim": d,
        "act_dim": a,
        "activation": "tanh",
        "layers": layers,
        "obs_norm": {
            "mean": rng.uniform(-0.5, 0.5, d).tolist(),
            "var": rng.uniform(0.01, 2.0, d).tolist(),
        },
        "action_scale": [0.9] * a,
        "action_bias": rng.uniform(-0.1, 0.1, a).tolist(),
    }
    path.write_text(json.dumps(file))
    return path


def observations(policy: hisrl.Policy, seed: int) -> np.ndarray:
    """1000 observations: 500 of the policy driving its env on a random road, 500 random
    vectors (far enough out that the normaliser clips some)."""
    venv = hisrl.SuspensionVectorEnv(policy.env_id, 10, policy.env_overrides)
    obs, _ = venv.reset(seed=seed)
    rows = []
    for _ in range(50):
        rows.append(obs)
        obs, *_ = venv.step(policy.act(obs))
    rng = np.random.default_rng(seed)
    rows.append(rng.normal(0.0, 3.0, (500, policy.obs_dim)).astype(np.float32))
    return np.concatenate(rows)


def run_onnx(path: Path, obs: np.ndarray) -> tuple[dict[str, str], dict[str, np.ndarray]]:
    """The checked model's metadata and its outputs on ``obs``, by onnxruntime."""
    model = onnx.load(str(path))
    onnx.checker.check_model(model, full_check=True)
    options = ort.SessionOptions()
    options.intra_op_num_threads = 1
    session = ort.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])
    assert [i.name for i in session.get_inputs()] == ["obs"]
    assert session.get_inputs()[0].shape == ["batch", obs.shape[1]]
    names = [o.name for o in session.get_outputs()]
    outputs: list[Any] = session.run(names, {"obs": obs})
    meta = {p.key: p.value for p in model.metadata_props}
    return meta, dict(zip(names, outputs))


def check(policy: hisrl.Policy, path: Path, seed: int) -> dict[str, str]:
    """Exports ``policy`` to ``path`` and compares onnxruntime with ``Policy.act``."""
    policy.to_onnx(path)
    obs = observations(policy, seed)
    meta, out = run_onnx(path, obs)
    expected = policy.act(obs)
    action = out["action"]
    assert action.shape == expected.shape and action.dtype == np.float32
    assert np.abs(action).max() <= 1.0
    diff = float(np.abs(action - expected).max())
    assert diff < 1e-5, f"max |onnxruntime - Policy.act| = {diff}"
    assert np.ptp(expected) > 0.1, "the observations give varied actions"
    if "force" in out:
        max_force = float(meta["max_force_n"])
        np.testing.assert_allclose(out["force"], expected * max_force, rtol=0, atol=max_force * 1e-5)
    return meta


def test_the_shipped_policy_runs_in_onnxruntime_as_policy_act(tmp_path: Path) -> None:
    policy = hisrl.Policy.load(SHIPPED)
    meta = check(policy, tmp_path / "ppo-default.onnx", seed=0)
    assert meta["env_id"] == policy.env_id == "HisClassic-Realistic-v0"
    assert meta["mirror"] == "true"
    assert meta["max_force_n"] == "2000"
    assert len(json.loads(meta["obs_names"])) == policy.obs_dim


@pytest.mark.parametrize("env_id", ["Passive-Active-v0", "HisPaper-SemiActive-v0"])
def test_a_random_policy_of_another_env_runs_in_onnxruntime_as_policy_act(
    tmp_path: Path, env_id: str
) -> None:
    policy = hisrl.Policy.load(random_policy(env_id, tmp_path / "policy.json"))
    meta = check(policy, tmp_path / "random.onnx", seed=1)
    assert meta["mirror"] == "false"
    # a semi-active env's actions are valve openings: no force output
    assert ("max_force_n" in meta) == (env_id == "Passive-Active-v0")


def test_an_unwritable_path_is_an_os_error_naming_it(tmp_path: Path) -> None:
    policy = hisrl.Policy.load(SHIPPED)
    with pytest.raises(OSError, match="missing"):
        policy.to_onnx(tmp_path / "missing" / "policy.onnx")
