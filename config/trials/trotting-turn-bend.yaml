# Trotting, turning left by bending: bend_increment on the left trunk muscles during
# [1 s, 4 s). Target: heading >= 10 deg left at the end of stimulation.
# Tuned (with salamander-sim): trotting.yaml's pattern with bend_increment 0.0025 (~2.5 deg per
# trunk joint). The bend rotates the trunk axis to the left at once (by ~30 deg at 4 s in a
# run with 0.003) but the centre-of-mass path follows it only weakly and chaotically: with seeds
# 1, 2, 3 this file turns +10.4, +19.6 and +21.8 deg (seed 3 puts the head on the ground at the
# end); the straight trot heads -4.9, +11.1, -2.1 deg. 0.002 turned +6, +2, -3 deg; 0.003
# turned -23 deg with seed 1 (+28, +22 with seeds 2, 3, one of them touching the ground);
# >= 0.005 put the head or trunk on the ground.
# The turning strength below (bend_increment / sidestep_amplitude) is the turning experiment's
# choice, written back by `salamander-experiment turning` (docs/experiments.md, docs/results.md):
# the strongest smooth setting of one grid; the hand-tuned values described above were replaced.
trial:
  environment: ground
  duration_s: 5.0
  seed: 1
  stimulation_end_s: 4.0   # turn_start_s + turn_duration_s
controller:
  plugin: prescribed
  prescribed:
    gait: trotting
    frequency_Hz: 2.0
    onset_s: 1.0
    axial_phase_offset: 0.5
    axial_amplitude: 0.01
    tail_amplitude: 0.01
    protractor_amplitude: 0.07
    retractor_amplitude: 0.07
    abductor_amplitude: 0.12
    adductor_amplitude: 0.08
    abductor_lead: 0.09
    knee_tonic: 0.25
    fore_amplitude_scale: 1.15
    hind_amplitude_scale: 0.85
    turn_strategy: bend
    turn_direction: 1        # left
    turn_start_s: 1.0
    turn_duration_s: 3.0
    bend_increment: 0.004
