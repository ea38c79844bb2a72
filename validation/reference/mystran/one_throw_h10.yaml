name: one throw, coarse
material: {E: 210 GPa, nu: 0.3, rho: 7850 kg/m^3}
crankshaft:
  crank_radius: 43 mm
  throw_angles: [0]
  journals: {diameter: 55 mm, length: 60 mm}
  pins: {diameter: 48 mm, length: 26 mm}
  webs: {thickness: 19 mm, width: 80 mm, pin_extent: 30 mm, counterweight_extent: 50 mm}
mesh:
  max_element_length: 10 mm
  web_element_size: 10 mm
boundary: {type: free}
analysis: {n_modes: 10}
