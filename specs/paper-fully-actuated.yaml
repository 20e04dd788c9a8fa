# The fully-actuated brushbot of Notomista et al. (2019), Sec. "Design and control".
# Published: l = 0.01 m, m r = 1e-4 kg m, E = 2.1e11 N/m^2, I = (1/4) pi (1.2 mm)^4
# (a round steel rod of 2.4 mm diameter), one rod per brush set, three sets tilted
# together by a 3-DOF Stewart platform.
# Not published, assumed here: the robot mass (250 g with three servos, three motors
# and a battery), the regime II geometry and the Stewart platform dimensions (chosen so
# the platform tilts the rods up to ~17 deg from vertical: inclinations down to ~73 deg).
name: paper-fully-actuated
model: resonant   # target.resonance needs it; far below resonance it equals the paper's model
robot:
  layout: holonomic
  mass: 250 g
  pivot_height: 30 mm
  motor_arm: 25 mm
  gravity_arm: 25 mm
  body: {length: 70 mm, width: 70 mm, height: 45 mm}
  stewart:
    crank_length: 10 mm
    link_length: 20 mm
    joint_radius: 22 mm
    servo_range: 60 deg
    servo_rate: 600 deg/s
    height: 17 mm
motor:
  unbalance: 1e-4 kg*m
  speed: {min: 1000 rpm, max: 20000 rpm}
  diameter: 12 mm
  length: 25 mm
brush:
  material:
    youngs_modulus: 2.1e11 N/m^2
    density: 7850 kg/m^3
    yield_strength: 250 MPa
    damping_ratio: 0.005
  section: {shape: circle, diameter: 2.4 mm}
  bristles: 1
  length: 10 mm
  inclination: {min: 73 deg, max: 88 deg}   # inside the platform's workspace (tilt <= 17 deg)
target:
  velocity: 3.5 cm/s
  resonance: true
limits:
  liftoff_margin: 1.5
  max_bend_angle: 8 deg
  stress_safety_factor: 2
