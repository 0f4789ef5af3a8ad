# Swimming, turning left by bending: bend_increment on every left axial muscle during
# [1 s, 4 s). Target: heading >= 30 deg left at the end of stimulation, upright.
# Tuned: swimming.yaml's pattern with swim_wave_cycles 1.3 (a shorter wave: of 0.7, 1.0, 1.3,
# 1.5 it kept the body upright longest), bend_increment 0.02 ramped in and out over 0.5 s.
# NOT FULLY REACHED: the heading target is met (about 35 deg) but the body rolls past 45 deg
# near the end of the stimulation. The model's water has no righting moment, and during a turn
# the mean lateral force on the down-slanted tail rolls the body; no limb posture, amplitude,
# wave length, ramp or bend increment we tried (0.005-0.1) kept it upright through the turn.
trial:
  environment: water
  duration_s: 5.0
  seed: 1
  stimulation_end_s: 4.0   # turn_start_s + turn_duration_s
controller:
  plugin: prescribed
  prescribed:
    gait: swimming
    frequency_Hz: 2.0
    swim_wave_cycles: 1.3
    axial_amplitude: 0.005
    tail_amplitude: 0.2
    swim_retractor: 0.5
    swim_limb_tonic: 0.2
    swim_hind_abduction: 0.8
    knee_tonic: 0.25
    turn_strategy: bend
    turn_direction: 1        # left
    turn_start_s: 1.0
    turn_duration_s: 3.0
    turn_ramp_s: 0.5
    bend_increment: 0.02
