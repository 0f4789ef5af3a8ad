"""Gymnasium environments of the salamander model (docs/python.md, "Gymnasium").

``import salamander.gym`` registers ``salamander/Walk-v0`` (the walking trial, on ground) and
``salamander/Swim-v0`` (the swimming trial, in water)::

    import gymnasium, salamander.gym
    env = gymnasium.make("salamander/Walk-v0")
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())

Action: one activation per muscle, 52 values in [0, 1] (``env.unwrapped.muscle_names`` order),
held for ``frame_skip`` control ticks (default 10: one env step = 10 ms of simulated time).

Observation (float64, 69 values): joint angles (27, rad) and rates (27, rad/s) in
``joint_names`` order, centre-of-mass position (3, m) and velocity (3, m/s), the trunk0
segment's orientation quaternion (4; w, x, y, z), heading (1, rad, unwrapped), feet down (4:
lf, rf, lh, rh; 1.0 or 0.0).

Reward per env step: forward speed (the COM's displacement along the world x axis, the
animal's initial heading, divided by the step's duration, m/s) minus an effort cost,
``effort_weight`` (default 0.1) times the mean squared activation of the action.

An episode ends (terminated) when the trial ends with a status other than ok: fell, diverged
(a numerical fault), controller_failed; it is truncated when the trial reaches its duration
(``duration_s``, default 10 s as the trial file). ``info`` holds ``status``, ``diagnosis``,
``time_s`` and the reward's two terms.

``reset(seed=s)`` seeds the environment's generator, which draws the trial's seed (its initial
perturbation): the same seed and the same actions give bit-identical observations.
"""
import math

import numpy as np

import gymnasium
from gymnasium import spaces

import salamander
import salamander.log

_FAILED = tuple(s for s in salamander.log.END_STATUSES if s != "ok")


class SalamanderEnv(gymnasium.Env):
    metadata = {"render_modes": []}

    def __init__(self, config="walking", duration_s=None, frame_skip=10, effort_weight=0.1, sets=(),
                 render_mode=None):
        if render_mode is not None:
            raise ValueError("salamander environments do not render (render_mode %r)" % (render_mode,))
        if int(frame_skip) != frame_skip or frame_skip < 1:
            raise ValueError("frame_skip: expected a whole number >= 1, found %r" % (frame_skip,))
        self.config = config
        self.duration_s = duration_s
        self.frame_skip = int(frame_skip)
        self.effort_weight = float(effort_weight)
        self.sets = list(sets)
        # The trial's own controller is never stepped (the actions replace it): the tonic plugin
        # is the lightest to build.
        self._trial = salamander.Trial(config, sets=self.sets, duration_s=duration_s, controller="tonic")
        self.muscle_names = self._trial.muscle_names
        self.joint_names = self._trial.joint_names
        self._trunk0 = self._trial.segment_names.index("trunk0")
        n_obs = 2 * len(self.joint_names) + 3 + 3 + 4 + 1 + 4
        self.action_space = spaces.Box(0.0, 1.0, shape=(len(self.muscle_names),), dtype=np.float64)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(n_obs,), dtype=np.float64)

    def _observe(self):
        s = self._trial.state()
        return np.concatenate([
            s["joint_angle_rad"], s["joint_rate_rad_s"], s["com_m"], s["com_velocity_m_s"],
            s["segment_quaternion"][self._trunk0], [s["heading_rad"]],
            s["foot_down"].astype(np.float64)]).astype(np.float64)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        trial_seed = int(self.np_random.integers(0, 2**63 - 1))
        self._trial = salamander.Trial(self.config, sets=self.sets, duration_s=self.duration_s,
                                       controller="tonic", seed=trial_seed)
        obs = self._observe()
        return obs, {"status": "ok", "diagnosis": "", "time_s": self._trial.time_s, "trial_seed": trial_seed}

    def step(self, action):
        a = np.asarray(action, dtype=np.float64).reshape(-1)
        if a.shape != (len(self.muscle_names),):
            raise ValueError("action: expected %d activations, found shape %s" % (len(self.muscle_names), a.shape))
        a = np.clip(a, 0.0, 1.0)
        t0, x0 = self._trial.time_s, self._trial.state()["com_m"][0]
        acts = a.tolist()
        running = True
        for _ in range(self.frame_skip):
            running = self._trial.step(acts)
            if not running:
                break
        t1 = self._trial.time_s
        obs = self._observe()
        speed = (obs[2 * len(self.joint_names)] - x0) / (t1 - t0) if t1 > t0 else 0.0
        effort = self.effort_weight * float(np.mean(a * a))
        status = self._trial.status
        terminated = status in _FAILED
        truncated = not running and not terminated
        if not math.isfinite(speed):
            speed, terminated = 0.0, True
        info = {"status": status, "diagnosis": self._trial.diagnosis, "time_s": t1, "forward_speed_m_s": speed,
                "effort_cost": effort}
        return obs, speed - effort, terminated, truncated, info


def _register():
    for env_id, config in (("salamander/Walk-v0", "walking"), ("salamander/Swim-v0", "swimming")):
        if env_id not in gymnasium.registry:
            gymnasium.register(id=env_id, entry_point="salamander.gym:SalamanderEnv", kwargs={"config": config})


_register()
