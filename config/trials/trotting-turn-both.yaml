# Trotting, turning left by bending and side-stepping together during [1 s, 4 s).
# Tuned: trotting.yaml's pattern, bend 0.002 with side-step 0.04 (bend 0.001 + side-step 0.03
# turned 18 deg). Seeds 1, 2, 3 (salamander-sim): +33, +32, +38 deg, upright; the straight trot
# heads -5, +11, -2 deg.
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
    turn_strategy: both
    turn_direction: 1        # left
    turn_start_s: 1.0
    turn_duration_s: 3.0
    bend_increment: 0.004
    sidestep_amplitude: 0.08
