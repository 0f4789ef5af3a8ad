# Walking, turning left by side-stepping with the fore-limb elbows during [1 s, 4 s): left elbow
# extensor on Eq. 2 / flexor on Eq. 3, right elbow the reverse, 0.08 cycle ahead of the leg's
# protractor, on top of knee_tonic. Target: heading >= 10 deg left at the end of stimulation.
# Tuned: walking.yaml's pattern with adductor 0.07 (all limbs) for head clearance;
# sidestep_amplitude 0.15 (0.03-0.05 turned < 2 deg, 0.1 about -5 deg; the same trial without
# the turn heads -9.8 deg); turn_ramp_s 0.5 (switching the elbows at full amplitude at 1 s put the
# head on the ground within 0.1 s). Seeds 1, 2, 3 (salamander-sim): +20, +19, +11 deg, upright.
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
    turn_strategy: sidestep
    turn_direction: 1        # left
    turn_start_s: 1.0
    turn_duration_s: 3.0
    turn_ramp_s: 0.5
    sidestep_amplitude: 0.06
