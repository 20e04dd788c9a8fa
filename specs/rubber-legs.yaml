# A 7 g single-brush robot standing on four rubber legs (1.2 mm cast silicone
# rods) with a coin motor and a CR1025 cell.  The rubber's figures are typical
# of a shore-40A silicone: E about 1.5 MPa, density 1100 kg/m^3.
name: rubber-legs
model: quasi-static
robot:
  layout: single
  mass: 7 g
  body: {length: 32 mm, width: 22 mm, height: 7 mm}
motor:
  unbalance: 2e-8 kg*m
  speed: {min: 3000 rpm, max: 14000 rpm}
  shape: coin
brush:
  material:
    youngs_modulus: 1.5 MPa
    density: 1100 kg/m^3
    yield_strength: 5 MPa
    damping_ratio: 0.1
  section: {shape: circle, diameter: 1.2 mm}
  bristles: 4
  length: {min: 3 mm, max: 8 mm}
  inclination: {min: 40 deg, max: 80 deg}
target:
  velocity: 1 cm/s
components:
  motor: coin-10x2.7
  battery: cr1025
