# crankfe sweep file: counterweight steps on the installed I4 (paper §5.4, Figs. 9-10).
#
#   crankfe sweep cases/counterweights.yaml [--workers 2]
#
# Ranks every variant by the RMS at the target journal under one load case, and reports
# its static and couple unbalance.  Webs are numbered 1..8 front to rear; on this
# 0/180/180/0 crank the counterweight sides of webs 1, 4, 5, 8 (and of 2, 3, 6, 7)
# balance each other, statically and as couples.  See docs/firing-and-sweep.md.
# Shape steps of fan counterweights (radius, half-angle, thickness; paper Fig. 9) need a
# base case with fan webs: see counterweights_fan.yaml.

name: Counterweight steps, installed I4
base_case: i4_installed.yaml      # relative to this file
target: J2                        # the journal the paper found most loaded
load_case: LC3
quantity: relative_acceleration   # default: the base case's load_cases.quantity
limits:                           # reject unbalanced variants
  static_unbalance: 1e-4 kg m     # ~ ISO 21940-11 G 6.3 for a 10 kg rotor at 6000 rpm
  couple_unbalance: 2e-5 kg m^2   # the static limit times half the bearing span

steps:                            # cumulative, like the paper's additive steps (Fig. 9)
  - name: step1
    description: 80 g pieces at 60 mm on webs 1, 4, 5, 8
    change: [{webs: [1, 4, 5, 8], mass: 80 g, centroid_radius: 60 mm}]
  - name: step2
    description: step 1 + 80 g pieces at 60 mm on webs 2, 3, 6, 7
    change: [{webs: [2, 3, 6, 7], mass: 80 g, centroid_radius: 60 mm}]
  - name: step3
    description: step 2 + another 80 g at 65 mm on webs 1, 4, 5, 8
    change: [{webs: [1, 4, 5, 8], mass: 80 g, centroid_radius: 65 mm}]

variants:                         # stand-alone variants of the base case
  - name: extent+5mm
    description: "every web 5 mm longer on the counterweight side (re-condenses the webs, slow)"
    change: [{counterweight_extent: 5 mm}]
  - name: one-sided
    description: a piece on web 1 only - unbalanced, rejected by the limits
    change: [{webs: [1], mass: 80 g, centroid_radius: 60 mm}]

grid:                             # every combination, on the balanced set of webs
  webs: [1, 4, 5, 8]
  mass: [40 g, 120 g, 160 g]
  centroid_radius: [50 mm, 65 mm]
