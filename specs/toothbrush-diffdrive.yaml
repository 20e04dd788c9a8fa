# A differential-drive swarm brushbot in the spirit of the paper's Sec. "Brushbots in
# swarm robotics": two nylon brush sets at track width W, one pager motor on each.
name: toothbrush-diffdrive
model: quasi-static
robot:
  layout: differential
  mass: 60 g
  track_width: 40 mm
  pivot_height: 12 mm
  motor_arm: 15 mm
  gravity_arm: 15 mm
  inertia_about_pivot: 2e-5 kg*m^2
  body: {length: 45 mm, width: 50 mm, height: 18 mm}
  body_radius: 32 mm
motor:
  unbalance: 1e-7 kg*m
  speed: {min: 2000 rpm, max: 14000 rpm}
  time_constant: 40 ms
  shape: cylinder
  diameter: 7 mm
  length: 20 mm
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 40
  length: {min: 4 mm, max: 25 mm}
  inclination: {min: 15 deg, max: 75 deg}
target:
  velocity: 3 cm/s
  resonance: false
limits:
  liftoff_margin: 1.5
  max_bend_angle: 8 deg
  stress_safety_factor: 2
