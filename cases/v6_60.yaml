# crankfe case file: a 60 deg V6 with split pins (`crankfe check/draw/firing/runup cases/v6_60.yaml`).
#
# Three throws 120 deg apart (0/120/240), two cylinders per throw on 60 deg banks, each
# cylinder on its own half-pin: the pin of every throw is split by 60 deg (the odd
# cylinder's half-pin at a - 30 deg, the even one's at a + 30 deg) and the two halves are
# joined by an 8 mm flying web, so every pair fires bank + split = 120 deg apart and the
# engine fires evenly every 120 deg.  Cylinders 2t-1 and 2t on throw t, odd ones on the
# bank at +30 deg from +y (towards +z), even ones at -30 deg.  No firing_order: the
# default, derived from the throws (docs/firing-and-sweep.md), is 1-4-2-6-5-3.
# The flying web is modelled as a straight bar between the half-pin centres (see
# docs/case-format.md, `engine`).  Not a real engine: the I4 shaft's journals, webs and
# block with V6 throws.

name: 60 deg V6, split pins, installed in the engine block

material: {E: 210 GPa, nu: 0.3, rho: 7850 kg/m^3}

crankshaft:
  crank_radius: 43 mm
  throw_angles: [0, 120, 240]       # degrees: the mid-angle of each split pin's halves
  journals:
    diameter: 55 mm
    length: 24 mm
    overrides: {1: {length: 30 mm}, 4: {length: 30 mm}}
  pins: {diameter: 48 mm, length: 30 mm}   # between the webs: two 11 mm half-pins + flying web
  webs: {thickness: 19 mm, width: 80 mm, pin_extent: 30 mm, counterweight_extent: 50 mm}
  nose: {diameter: 38 mm, length: 50 mm}
  flange: {diameter: 85 mm, length: 20 mm}
  reciprocating_mass: 0.55 kg       # piston + small end, per cylinder, along its bank axis

lumped_masses:
  pulley:
    x: 20 mm
    mass: 1.2 kg
    inertia: {Ixx: 3.5e-3 kg m^2, Iyy: 1.9e-3 kg m^2, Izz: 1.9e-3 kg m^2}
  flywheel:
    relative_to: flange
    x: 10 mm
    mass: 7.0 kg
    inertia: {Ixx: 0.09 kg m^2, Iyy: 0.046 kg m^2, Izz: 0.046 kg m^2}

mesh: {max_element_length: 10 mm}

boundary:
  type: installed
  bearings:                 # one per main journal, J1..J4 (values are per bearing)
    ky: 5e8 N/m
    kz: 5e8 N/m
    cy: 2000 N s/m
    cz: 2000 N s/m
    n_sets: 3
  block:
    mass: 40 kg
    cg: [170 mm, 120 mm, 0 mm]
    inertia: {Ixx: 0.8 kg m^2, Iyy: 1.0 kg m^2, Izz: 0.9 kg m^2}
    mounts:
      - {position: [0 mm, 100 mm, 200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}
      - {position: [0 mm, 100 mm, -200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}
      - {position: [360 mm, 100 mm, 200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}
      - {position: [360 mm, 100 mm, -200 mm], kx: 2e5 N/m, ky: 2e5 N/m, kz: 2e5 N/m,
         cx: 200 N s/m, cy: 200 N s/m, cz: 200 N s/m}

analysis:
  f_max: 2000 Hz

load_cases:
  bore: 86 mm
  gas_pressure: 60 bar
  conrod_length: 143 mm
  excitation:
    type: harmonic
    rpm: 3000 rpm
    pressure_file: i4_pressure_trace.csv
    pressure_unit: bar
    max_order: 12
    inertia_forces: {conrod_length: 143 mm, rotating_mass: 0.4 kg}
  runup:
    rpm: {from: 800 rpm, to: 6500 rpm, step: 25 rpm}
    load_case: LC3

engine:
  layout: V
  bank_angle: 60 deg
  split_angle: 60 deg       # half-pins at throw angle -30 deg (odd cylinder) and +30 deg (even)
  flying_web: {thickness: 8 mm, width: 48 mm}   # width default: the pin diameter
  rotation: clockwise       # seen from the front (pulley end): +y towards +z (the default)
