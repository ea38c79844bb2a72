# crankfe sweep file: fan counterweight shape steps on the installed I4 with fan webs
# (paper §5.4, Figs. 9-10).
#
#   crankfe sweep cases/counterweights_fan.yaml [--workers 2]
#
# The base case, cases/i4_fan_installed.yaml, has fan counterweights (85 mm radius,
# +-70 deg, 15 mm thick) on webs 1, 4, 5, 8 and plain arms on webs 2, 3, 6, 7.  The
# variants change the counterweights' shape, the way Fig. 9 steps a counterweight:
# mass, stiffness and unbalance change together (each changed web is condensed again:
# seconds per distinct web).  Every variant is ranked by the RMS at the target journal
# under one load case, with its static and couple unbalance against the limits.
# Webs are numbered 1..8 front to rear.  See docs/firing-and-sweep.md.
#
# A change's `counterweight:` sets a dimension (radius, half_angle, thickness) or changes
# it (radius_change, half_angle_change, thickness_change: added, after any setting);
# `counterweight: none` removes it; a web without one gains it when radius and
# half_angle are given.  Plain angles are degrees.

name: Fan counterweight shape steps, installed I4
base_case: i4_fan_installed.yaml  # relative to this file
target: J2
load_case: LC3
quantity: relative_acceleration
limits:                           # reject unbalanced variants
  static_unbalance: 1e-4 kg m
  couple_unbalance: 2e-5 kg m^2

steps:                            # cumulative, like the paper's additive steps (Fig. 9)
  - name: radius+5mm
    description: counterweights on webs 1, 4, 5, 8 reach 5 mm further (90 mm)
    change: [{webs: [1, 4, 5, 8], counterweight: {radius_change: 5 mm}}]
  - name: angle+10deg
    description: step 1 + sectors 20 deg wider (+-80 deg)
    change: [{webs: [1, 4, 5, 8], counterweight: {half_angle_change: 10}}]
  - name: eight
    description: step 2 + counterweights on webs 2, 3, 6, 7 too (an 8-counterweight crank)
    change: [{webs: [2, 3, 6, 7], counterweight: {radius: 85 mm, half_angle: 70, thickness: 15 mm}}]

variants:                         # stand-alone variants of the base case
  - name: radius80mm
    description: counterweights on webs 1, 4, 5, 8 cut back to 80 mm
    change: [{webs: [1, 4, 5, 8], counterweight: {radius: 80 mm}}]
  - name: full-thickness
    description: counterweights as thick as their webs (19 mm)
    change: [{webs: [1, 4, 5, 8], counterweight: {thickness: 19 mm}}]
  - name: one-sided
    description: web 1's counterweight 10 mm longer only - unbalanced, rejected by the limits
    change: [{webs: [1], counterweight: {radius_change: 10 mm}}]
