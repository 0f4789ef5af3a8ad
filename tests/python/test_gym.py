"""salamander.gym: the Gymnasium environments (docs/python.md, "Gymnasium")."""
import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import salamander.gym  # noqa: F401  (registers the environments)


@pytest.mark.parametrize("env_id", ["salamander/Walk-v0", "salamander/Swim-v0"])
def test_check_env_passes(env_id):
    env = gymnasium.make(env_id, duration_s=0.3)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    # Only the unbounded observation space is warned about (joint rates and positions have no
    # natural bound).
    others = [str(w.message) for w in caught if "infinity" not in str(w.message)]
    assert others == []
    assert env.observation_space.shape == (69,) and env.action_space.shape == (52,)


def rollout(seed, actions):
    env = gymnasium.make("salamander/Walk-v0", duration_s=0.3)
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append(obs)
        out.append(np.array([reward]))
    return np.concatenate(out)


def test_the_same_seed_and_actions_give_bit_identical_observations():
    actions = np.random.default_rng(7).uniform(0, 1, size=(8, 52))
    a, b = rollout(5, actions), rollout(5, actions)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, rollout(6, actions))


def test_episodes_end_by_duration_or_failure():
    env = gymnasium.make("salamander/Walk-v0", duration_s=0.05, frame_skip=10)
    env.reset(seed=1)
    ends = []
    for _ in range(5):
        _, reward, terminated, truncated, info = env.step(np.full(52, 0.1))
        ends.append((terminated, truncated))
        assert np.isfinite(reward) and info["status"] == "ok"
        assert reward == pytest.approx(info["forward_speed_m_s"] - info["effort_cost"])
        assert info["effort_cost"] == pytest.approx(0.1 * 0.01)
    assert ends == [(False, False)] * 4 + [(False, True)]
    assert info["time_s"] == pytest.approx(0.05)
    with pytest.raises(ValueError, match="action: expected 52 activations"):
        env.step(np.zeros(3))
