# Walking: the cpg network at drive 2 (stepping range 1-3): limbs in the network's trot pattern
# (diagonals in phase, adjacent limbs antiphase), the body entrained by the limbs.
# Tuned (cpg parameters only; measured seed 1, 10 s: status ok, upright, forward, 0.28 BL/s,
# 0.55 m; docs/cpg.md "Walking with the body"):
#  - frequency: limb_c_nu0 = body_c_nu0 = 1.6 Hz (slopes 0.2 Hz per drive unit kept), i.e. 2.0 Hz
#    at d = 2. The model's muscles (Table 2) are strong against the 38 g body and tuned gaits sit
#    at the paper's 2 Hz: the prescribed trot diverges at 1 Hz and at 0.4 Hz (head below -1 mm
#    within 1 s), and with the reference 0.4 Hz the cpg could not reach 0.1 BL/s.
#  - limb_pattern burst: Eqs. 2-3 of the paper in the limb oscillator's phase (docs/cpg.md), with
#    the prescribed trot's amplitudes at r = R = 0.393: protractor/retractor 0.07 (gain_limb
#    0.178), abductor 0.12 (0.305), adductor 0.08 (0.204), fore x1.15, hind x0.85, no tonic
#    abduction; knees/elbows tonic 0.25.
#  - gain_axial = gain_tail = 0.015: axial peak 2 R 0.015 = 0.01, the prescribed trot's.
#  - amplitude_rate 2 /s (time constant 1 s): the rhythm grows out of the stance posture over
#    ~2 s (like the prescribed trot's onset_s); with the reference 20 /s the head touched the
#    ground at 0.13 s, with 5 /s at 0.63 s.
trial:
  environment: ground      # ground | water
  duration_s: 10.0         # simulated time, s
  seed: 1                  # draws the initial oscillator phases (uniform in [0, 2 pi))
controller:
  plugin: cpg
  cpg:
    drive_left: 2.0        # descending drive to the left oscillators (body left, lf, lh)
    drive_right: 2.0       # descending drive to the right oscillators (body right, rf, rh)
    limb_c_nu0: 1.6        # limb nu = 0.2 d + 1.6 Hz: 2.0 Hz at d = 2
    limb_c_R1: 0.0         # limb R = 0.393 over the whole stepping range (= the reference R(2)):
    limb_c_R0: 0.393       #   a drive difference must not make one side's strides longer
    body_c_nu0: 1.6        # body nu = 0.2 d + 1.6 Hz (entrained by the limbs anyway)
    amplitude_rate: 2.0    # a, 1/s: amplitudes settle over ~2 s
    limb_pattern: burst    # Eqs. 2-3 shape in the limb phase
    gain_axial: 0.015      # neck and trunk: peak 0.01 at d = 2
    gain_tail: 0.015       # tail: peak 0.01 at d = 2
    gain_limb: 0.178       # protractor/retractor amplitude 0.07 at r = R
    gain_abductor: 0.305   # abductor burst 0.12 at r = R
    gain_adductor: 0.204   # adductor 0.08 in stance at r = R
    abductor_tonic: 0.0
    adductor_tonic: 0.0
    extensor_tonic: 0.25   # knees/elbows tonic
    flexor_tonic: 0.25
    fore_limb_scale: 1.15  # the fore limbs carry most of the weight
    hind_limb_scale: 0.85
    gain_sidestep: 0.15    # d_left - d_right = 0.5: elbow side-step pattern 0.03 at r = R (turns)
