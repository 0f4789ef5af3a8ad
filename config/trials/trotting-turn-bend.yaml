# Trotting, "turning left" by bending: bend_increment on the left trunk muscles during
# [1 s, 4 s). Target: heading >= 10 deg left at the end of stimulation.
# NOT REACHED: in this model a left bend rotates the trunk axis to the left (+35 deg at 4.5 s)
# while the centre of mass path turns right (-12 deg; straight trot +8.5 deg): the bent trunk
# turns the two girdles the opposite ways and the hind legs push the path to the right.
# Increments 0.001-0.003 gave -8..-12 deg; >= 0.005 put the head or trunk on the ground.
# The trotting pattern of trotting.yaml, bend_increment 0.003.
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
    bend_increment: 0.003
