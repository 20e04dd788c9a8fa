# The classic toothbrush-head brushbot: a cut-off toothbrush head (nylon 6/6 tufts)
# with a coin vibration motor glued on top. Runs the motor near the bristles'
# natural frequency.
name: toothbrush-head
model: resonant
robot:
  layout: single
  # no mass: the robot weighs what its printed head, motor and bristles weigh
  # (optimize builds the parts and iterates until design and mass agree)
  pivot_height: 8 mm
  motor_arm: 10 mm
  gravity_arm: 10 mm
  body: {length: 30 mm, width: 14 mm, height: 10 mm}
motor:
  unbalance: 4e-7 kg*m
  speed: {min: 1000 rpm, max: 12000 rpm}
  time_constant: 25 ms
  shape: coin
  diameter: 10 mm
  length: 3.4 mm
brush:
  material: nylon-6-6
  section: {shape: circle, diameter: {min: 0.12 mm, max: 0.3 mm}}
  bristles: {min: 100, max: 1500}
  length: {min: 6 mm, max: 14 mm}
  inclination: {min: 20 deg, max: 80 deg}
target:
  velocity: 1 cm/s
  resonance: true
limits:
  liftoff_margin: 1.5
  max_bend_angle: 10 deg
  stress_safety_factor: 2
  max_length_to_body: 0.6
