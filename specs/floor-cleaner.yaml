# A 500 g floor-cleaning brushbot: a 200 x 180 mm differential-drive body on
# sixteen nylon tufts (eight per side), two 12 mm vibration motors, a
# 1000 mAh LiPo cell and an ESP8266 board.
name: floor-cleaner
model: quasi-static
robot:
  layout: differential
  mass: 500 g
  track_width: {min: 120 mm, max: 150 mm}
  body: {length: 200 mm, width: 180 mm, height: 40 mm}
motor:
  unbalance: 4e-6 kg*m
  speed: {min: 2000 rpm, max: 9000 rpm}
  shape: cylinder
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.3 mm}
  bristles: 200
  length: {min: 8 mm, max: 30 mm}
  inclination: {min: 20 deg, max: 75 deg}
target:
  velocity: 3 cm/s
limits:
  max_length_to_body: 0.3
components:
  motor: cylinder-12x25
  battery: lipo-1s-1000
  board: wemos-d1-mini
