# Swimming in water: one travelling wave from head to tail (the lag from the neck to tail0 sums
# to one cycle, head leading), the limbs folded back by the retractors (protractors off).
# Target: forward at every frequency 1-6 Hz (run with --set controller.prescribed.frequency_Hz=F).
# Tuned (controller parameters only):
#  - tail_amplitude 0.2 >> axial_amplitude 0.005: the tail muscles are ~10x weaker than the
#    trunk's (Table 2) while the trunk bends ~5 deg per joint at 0.005.
#  - swim_hind_abduction 0.8: the hind limbs' tips tilted up act as hydroplanes. The model's
#    water has no righting moment (buoyancy cancels gravity at each segment centre) and the
#    tail slants down, so the thrust pitches the nose down; at >= 4 Hz the body still pitches
#    past 45 deg after 3.5-5 s (it keeps going forward, but is not upright); without the tilt it
#    did so about 1 s earlier.
trial:
  environment: water
  duration_s: 10.0
  seed: 1
controller:
  plugin: prescribed
  prescribed:
    gait: swimming
    frequency_Hz: 2.0
    swim_wave_cycles: 1.0
    axial_amplitude: 0.005
    tail_amplitude: 0.2
    swim_retractor: 0.5
    swim_limb_tonic: 0.2
    swim_hind_abduction: 0.8
    knee_tonic: 0.25
