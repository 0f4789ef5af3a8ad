# Walking, turning left by bending and side-stepping together during [1 s, 4 s).
# Tuned (with salamander-sim) as walking-turn-sidestep (adductor 0.07, turn_ramp_s 0.5,
# sidestep_amplitude 0.15) plus a small bend, 0.002 (bend 0.003 with side-step 0.08 turned
# +7 deg and put the head on the ground with seed 2). Seeds 1, 2, 3: +22, +24, +26 deg (seed 3
# touched the ground once). The same trial without the turn heads -9.8 deg.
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
    gait: walking
    frequency_Hz: 2.0
    axial_phase_offset: 0.5
    axial_amplitude: 0.005
    tail_amplitude: 0.005
    protractor_amplitude: 0.07
    retractor_amplitude: 0.07
    abductor_amplitude: 0.04
    abductor_lead: 0.09
    knee_tonic: 0.25
    adductor_amplitude: 0.07
    turn_strategy: both
    turn_direction: 1        # left
    turn_start_s: 1.0
    turn_duration_s: 3.0
    turn_ramp_s: 0.5
    bend_increment: 0.001
    sidestep_amplitude: 0.02
