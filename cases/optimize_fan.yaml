# crankfe optimisation file: the fan counterweights of the installed I4 with fan webs
# (cases/i4_fan_installed.yaml) found by an optimiser instead of picked from a hand-made
# list of steps (cases/counterweights_fan.yaml, paper §5.4, Figs. 9-10).
#
#   crankfe optimize cases/optimize_fan.yaml [--workers 2] [--out DIR]
#
# Webs 1, 4, 5, 8 carry the counterweights and move together (one radius, one
# half-angle), so the shaft stays balanced by symmetry and the limits hold; the
# objective is the RMS relative acceleration at J2 under LC3, as the sweep ranks it.
# Plain angles are degrees.  See docs/optimize.md for every key.

name: fan counterweights for the lowest J2 response
base_case: i4_fan_installed.yaml  # relative to this file
variables:
  - {name: cw_radius, webs: [1, 4, 5, 8], key: counterweight.radius, min: 75 mm, max: 95 mm}
  - {name: cw_half_angle, webs: [1, 4, 5, 8], key: counterweight.half_angle, min: 50, max: 85}
objective: {minimize: rms, quantity: relative_acceleration, journal: J2, load_case: LC3}
constraints:
  static_unbalance: {max: 1e-4 kg m}
  couple_unbalance: {max: 2e-5 kg m^2}
search:
  seed: 1
  population: 10        # differential evolution: 10 designs a generation ...
  generations: 2        # ... for 1 + 2 generations (30 evaluations, in parallel)
  local: cobyla         # then COBYLA from the best of them
  local_evaluations: 15
  tolerance: 1e-3       # COBYLA's last step, a fraction of each range (20 µm, 0.035 deg)
