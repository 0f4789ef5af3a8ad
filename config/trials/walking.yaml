# Walking on ground (Harischandra et al. 2010, Fig. 6): the prescribed pattern generators with
# the walking phase tables (limbs LF 0, RF 0.5, LH 0.64, RH 0.14 of a cycle; a travelling
# wave between the girdles), 500 ms cycle. Targets: duty factor 76 % +- 6, support by 3-4 feet.
# Tuned (controller parameters only), measured with seed 1 over [1 s, 10 s):
#  - amplitudes are small because the muscles are strong against the 38 g body (Eq. 1, Table 2):
#    axial/tail 0.005 (the trunk bends ~+-5 deg per joint; 0.01 put 2 feet down > 20 % of the
#    time), protractor/retractor 0.07 (+-20 deg of protraction), abductor 0.04 / adductor 0.06:
#    the adductor carries the body in stance, a stronger one lifts the body onto the joint stops
#    and the feet chatter (duty factor 0.6); a weaker one lets the head touch the ground when a
#    fore limb swings.
#  - fore_amplitude_scale 1.1: the fore limbs carry most of the weight (the tail rests on the
#    ground); 10 % more on the fore limbs raised the lowest head/trunk point from 0.5 mm to 1.8 mm.
#  - axial_phase_offset 0.5 (the default): the left trunk muscles fire in mid-stance of the left
#    fore limb. Offsets 0, 0.25, 0.75 and 0.55 put the head on the ground within 1-2 s.
trial:
  environment: ground
  duration_s: 10.0
  seed: 1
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
    adductor_amplitude: 0.06
    abductor_lead: 0.09
    knee_tonic: 0.25
    fore_amplitude_scale: 1.1
