# Walking: the cpg network at drive 2 (stepping range 1-3). Limb oscillators at
# nu = 0.2 * 2 = 0.4 Hz, R = 0.131 * 2 + 0.131 = 0.393; the body oscillators are entrained by the
# limbs (standing-wave S, trunk and tail in antiphase). Other parameters: plugin defaults.
trial:
  environment: ground      # ground | water
  duration_s: 10.0         # simulated time, s
  seed: 1                  # draws the initial oscillator phases (uniform in [0, 2 pi))
controller:
  plugin: cpg
  cpg:
    drive_left: 2.0        # descending drive to the left oscillators (body left, lf, lh)
    drive_right: 2.0       # descending drive to the right oscillators (body right, rf, rh)
    # Not yet tuned for a good gait: with the plugin defaults (gain_limb 0.4, adductor_tonic 0.3)
    # the body sinks (head below -1 mm) at ~0.2 s; these keep it up for the full 10 s.
    gain_limb: 0.2         # limb rhythm: activation = gain_limb r (1 +- cos), amplitude 0.079
    adductor_tonic: 0.5    # tonic adductor (abductor stays 0.2): presses the feet down
