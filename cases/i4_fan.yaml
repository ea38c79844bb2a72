# crankfe case file: a four-cylinder crankshaft with fan webs and 4 counterweights,
# free-free.
#
# The journals, pins, nose, flange, pulley, gear and flywheel of cases/i4_reference.yaml
# (bore 86 mm, stroke 86 mm), but real webs instead of rectangular blocks: every web is
# an arm with a boss around the pin and a boss around the journal, and webs 1, 4, 5, 8
# carry a counterweight shaped as a circular sector about the crank axis ("fan"),
# opposite their pin; webs 2, 3, 6, 7 are plain arms.  On this 0/180/180/0 crank the four
# counterweights balance each other statically and as couples.  The bare shaft is the
# validation crank i4_fan4 (validation/geometries.py).  Every key is described in
# docs/case-format.md; `crankfe check` prints each web's shape and exact mass properties.
#
# Units: plain numbers are SI (m, kg, s, Pa, N/m ...); strings with units such as
# "55 mm", "210 GPa" or "7850 kg/m^3" are converted.  Angles: plain numbers are degrees.
#
# Coordinates: x along the crank axis from the front (pulley) end, starting at the
# front face of the nose; y is the direction of throw 1 at top dead centre (the cylinder
# axis); z is lateral.  In-plane = x-y, out-plane = x-z.  A web's shape is drawn in its
# throw's plane: s radial from the crank axis towards the pin (the pin centre at
# s = 43 mm), tau tangential.
#
# Axial layout, front to rear (all parts touch face to face), as in i4_reference.yaml:
#   nose | J1 | web 1 | P1 | web 2 | J2 | web 3 | P2 | web 4 | J3 ... J5 | flange
#   x:   0   50   80      99   125     144  168 ...                 410 440  460 mm

name: I4 crankshaft with fan webs, 4 counterweights, free-free

material:
  E: 210 GPa          # Young's modulus
  nu: 0.3             # Poisson's ratio (or give G, the shear modulus, instead)
  rho: 7850 kg/m^3    # density

crankshaft:
  crank_radius: 43 mm           # half the stroke: journal axis to pin axis
  throw_angles: [0, 180, 180, 0]  # degrees, one per throw: 4 throws -> 5 journals, 8 webs

  journals:                     # main journals J1..J5, front to rear
    diameter: 55 mm
    length: 24 mm               # common value ...
    overrides:                  # ... replaced for single journals (numbered from 1)
      1: {length: 30 mm}
      3: {length: 26 mm}
      5: {length: 30 mm}

  pins:                         # crank pins P1..P4
    diameter: 48 mm
    length: 26 mm

  webs:                         # webs (arms) 1..8 front to rear; webs 2k-1 and 2k flank pin k
    shape: fan                  # arm + pin boss + journal boss (+ counterweight)
    thickness: 19 mm            # axial thickness
    arm_width: 60 mm            # the arm from the crank axis to the pin centre (>= pin diameter)
    pin_boss_radius: 33 mm      # disk about the pin centre (>= pin radius 24 mm)
    journal_boss_radius: 40 mm  # disk about the crank axis (>= journal radius 27.5 mm)
    counterweight:              # sector about the crank axis, centred opposite the pin
      radius: 85 mm             # outer radius (beyond the journal boss)
      half_angle: 70            # degrees: a 140 deg sector
      thickness: 15 mm          # thinner than the web, centred on its mid-plane
    overrides:                  # webs 2, 3, 6, 7: plain arms without a counterweight
      2: {counterweight: none}
      3: {counterweight: none}
      6: {counterweight: none}
      7: {counterweight: none}

  nose:  {diameter: 38 mm, length: 50 mm}   # front stub carrying pulley and gear
  flange: {diameter: 85 mm, length: 20 mm}  # rear flange carrying the flywheel

  # reciprocating_mass: 0.55 kg   # piston + small end at each pin; none on the bare shaft

# Rigid bodies with their centre of gravity on the crank axis at x (on the nose, a
# journal or the flange - never on a pin).  Inertia about the CG in global axes:
# Ixx is the polar (torsional) inertia, Iyy = Izz the diametral ones.
lumped_masses:
  pulley:                       # pulley with torsional damper, on the nose
    x: 20 mm
    mass: 1.2 kg
    inertia: {Ixx: 3.5e-3 kg m^2, Iyy: 1.9e-3 kg m^2, Izz: 1.9e-3 kg m^2}
  crank_gear:                   # timing gear, on the nose next to J1
    x: 42 mm
    mass: 0.25 kg
    inertia: {Ixx: 1.2e-4 kg m^2, Iyy: 6.5e-5 kg m^2, Izz: 6.5e-5 kg m^2}
  flywheel:                     # on the rear flange, 10 mm behind its front face
    relative_to: flange         # x measured from the flange (follows it if webs change)
    x: 10 mm
    mass: 7.0 kg
    inertia: {Ixx: 0.09 kg m^2, Iyy: 0.046 kg m^2, Izz: 0.046 kg m^2}

mesh:
  max_element_length: 10 mm     # longest beam element

boundary:
  type: free                    # free-free: 6 rigid-body modes, reported apart

analysis:
  n_modes: 10                   # the first 10 elastic modes
  # f_max: 2000 Hz              # or: all modes below a frequency

# measurement_points:           # default: crankfe's built-in set
#   - {name: pulley_face, x: 5 mm}
#   - {name: J2_centre, x: 156 mm}
