# crankfe case file: the I4 reference crankshaft installed in its engine.
#
# The same shaft as cases/i4_reference.yaml, now with the reciprocating masses at the
# pins, five main bearings (springs + dashpots in y and z, three sets across each
# journal) connecting it to the engine block, a rigid body on four mounts to ground.
# See docs/case-format.md for every key; coordinates as in i4_reference.yaml.

name: I4 crankshaft installed in the engine block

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

load_cases:                 # firing loads (paper §3.2, §5.2): `crankfe firing` / `crankfe run`
  bore: 86 mm
  gas_pressure: 60 bar      # F_g = π D² P_g / 4 = 34.85 kN
  pin: 1                    # force at the first crank pin, as in the paper
  conrod_length: 143 mm     # piston-pin height: where the block takes the side thrust
  excitation: {type: random, f_min: 1 Hz, f_max: 2000 Hz, df: 1 Hz}   # flat, F_g²/2 over the band
  quantity: relative_acceleration   # ranks load cases and journals (journal minus block)
  compare_at: J2            # where Fig. 7 compares the load-case spectra
  # cases: default LC1 vertical, LC2 lateral, LC3 both (correlated); see docs/firing-and-sweep.md

requirements:               # limits the design must meet: each command judges those it has
  # results for and exits 3 if one fails (docs/case-format.md, docs/ci.md)
  - {name: light enough, quantity: mass, max: 26 kg}                        # check, modal, …
  - {name: balanced, quantity: static_unbalance, max: 1e-4 kg m}           # check
  - {name: first crank mode, quantity: first_mode, min: 400 Hz}          # modal, firing, run
  - {name: journal acceleration, quantity: rms, response: relative_acceleration,
     max: 5e4 m/s^2}                                                       # firing, run
  - {name: bearing force, quantity: bearing_force, max: 400 kN}            # firing, run
