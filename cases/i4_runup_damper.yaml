# crankfe case file: run-up of the installed I4 with a tuned rubber torsional damper on the
# nose (`crankfe runup cases/i4_runup_damper.yaml`).
#
# cases/i4_runup.yaml (the same shaft, bearings, block, mounts, pressure trace and speeds)
# plus crankshaft.damper: a ring of 3.0e-3 kg m^2 on a rubber spring of 3.0e4 N m/rad,
# sqrt(k/J)/2pi = 503 Hz, about the 507 and 565 Hz modes that wind the shaft up (the
# pulley against the flywheel), with 4.7 N m s/rad (a damping ratio c/(2 J w) of 0.25).  Compare
# the twist (pulley - flywheel) of the two run-ups: docs/firing-and-sweep.md.

name: I4 crankshaft installed in the engine block, run-up, tuned torsional damper

material: {E: 210 GPa, nu: 0.3, rho: 7850 kg/m^3}

crankshaft:
  crank_radius: 43 mm
  throw_angles: [0, 180, 180, 0]    # degrees
  journals:
    diameter: 55 mm
    length: 24 mm
    overrides: {1: {length: 30 mm}, 3: {length: 26 mm}, 5: {length: 30 mm}}
  pins: {diameter: 48 mm, length: 26 mm}
  webs: {thickness: 19 mm, width: 80 mm, pin_extent: 30 mm, counterweight_extent: 50 mm}
  nose: {diameter: 38 mm, length: 50 mm}
  flange: {diameter: 85 mm, length: 20 mm}
  reciprocating_mass: 0.55 kg       # piston + small end, at every pin, along y
  damper:                           # tuned rubber damper, its hub on the nose at the pulley
    type: rubber
    x: 20 mm
    ring_inertia: 3.0e-3 kg m^2
    stiffness: 3.0e4 N m/rad
    damping: 4.7 N m s/rad
    ring_mass: 1.0 kg

lumped_masses:
  pulley:
    x: 20 mm
    mass: 1.2 kg
    inertia: {Ixx: 3.5e-3 kg m^2, Iyy: 1.9e-3 kg m^2, Izz: 1.9e-3 kg m^2}
  crank_gear:
    x: 42 mm
    mass: 0.25 kg
    inertia: {Ixx: 1.2e-4 kg m^2, Iyy: 6.5e-5 kg m^2, Izz: 6.5e-5 kg m^2}
  flywheel:
    relative_to: flange
    x: 10 mm
    mass: 7.0 kg
    inertia: {Ixx: 0.09 kg m^2, Iyy: 0.046 kg m^2, Izz: 0.046 kg m^2}

mesh: {max_element_length: 10 mm}

boundary:
  type: installed
  bearings:                 # one per main journal, J1..J5 (values are per bearing)
    ky: 5e8 N/m             # total radial stiffness in y ...
    kz: 5e8 N/m             # ... and z, shared by the spring sets
    cy: 2000 N s/m          # damping
    cz: 2000 N s/m
    n_sets: 3               # spring sets spread across the journal width (resist tilting)
    # overrides: {3: {ky: 6e8 N/m, kz: 6e8 N/m}}   # e.g. a stiffer thrust bearing
  block:                    # engine block as a rigid body; omit it to tie bearings to ground
    mass: 45 kg
    cg: [220 mm, 120 mm, 0 mm]          # x, y, z of its centre of gravity
    inertia: {Ixx: 0.9 kg m^2, Iyy: 1.2 kg m^2, Izz: 1.1 kg m^2}
    mounts:                 # linear springs (and dashpots) in x, y, z to ground
      - {position: [0 mm, 100 mm, 200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}
      - {position: [0 mm, 100 mm, -200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}
      - {position: [460 mm, 100 mm, 200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}
      - {position: [460 mm, 100 mm, -200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}

analysis:
  f_max: 2000 Hz            # all modes below 2 kHz

load_cases:
  bore: 86 mm
  gas_pressure: 60 bar      # the trace is scaled to this peak
  conrod_length: 143 mm     # side thrust F_g tan(beta) and its reaction on the block
  excitation:
    type: harmonic
    rpm: 3000 rpm           # the speed of `crankfe firing` on this case
    pressure_file: i4_pressure_trace.csv
    pressure_unit: bar
    max_order: 12           # orders 0.5 ... 12
    firing_order: [1, 3, 4, 2]
    inertia_forces: {conrod_length: 143 mm, rotating_mass: 0.4 kg}
  runup:
    rpm: {from: 800 rpm, to: 6500 rpm, step: 25 rpm}
    load_case: LC3
