# Walking, turning left by bending: bend_increment on the left trunk muscles (trunk4..trunk0)
# during [1 s, 4 s). Target: heading >= 10 deg left at the end of stimulation, upright.
# Tuned (with salamander-sim): walking.yaml's pattern turned only +5..+8 deg with bends of
# 0.003-0.004, and larger bends put the head on the ground with adductors of 0.065-0.07; so a
# stronger adductor (0.075 on all limbs instead of 0.06, fore x1.1) for head clearance,
# turn_ramp_s 0.5 (the increment ramps in and out; a step at 1 s put the head down) and
# bend_increment 0.006 (~6 deg per trunk joint). The stepping is chaotic: with seeds 1, 2, 3
# this file turns +28, +17 and +2 deg (all upright); 0.004, 0.005 and 0.0065 gave +3, +7 and
# +16 deg with seed 1. The same trial without the turn heads -2.7 deg.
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
    adductor_amplitude: 0.075
    turn_strategy: bend
    turn_direction: 1        # left
    turn_start_s: 1.0
    turn_duration_s: 3.0
    turn_ramp_s: 0.5
    bend_increment: 0.001
