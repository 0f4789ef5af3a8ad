# Trotting on ground: diagonal limbs in phase, adjacent limbs half a cycle apart; trunk joints in
# phase, tail and neck in antiphase (a standing wave); 500 ms cycle. Targets: duty factor
# 60 % +- 6, mostly two feet down.
# Tuned (controller parameters only), seed 1, window [1 s, 10 s):
#  - a longer swing than the pattern's natural 20.8 % (the brief allows separate pair
#    amplitudes): abductor 0.12 > adductor 0.08 lifts each foot for ~35 % of the cycle (duty 0.65;
#    0.10 gave 0.68, 0.14 put the head on the ground).
#  - fore_amplitude_scale 1.15 / hind_amplitude_scale 0.85: with two feet down the body tips over
#    the support diagonal; stronger fore limbs keep the head 3-7 mm above the ground (equal
#    scales: the head touched the ground after 2-7 s).
#  - onset_s 1.0: the pattern grows from the stance posture over the first second; at full
#    amplitude from t = 0 the first steps threw the head onto the ground in most settings.
#  - axial/tail 0.01, protractor/retractor 0.07, axial_phase_offset 0.5 as for walking.
trial:
  environment: ground
  duration_s: 10.0
  seed: 1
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
