# A 15 g differential-drive brushbot on a CR2032 coin cell: two 10 mm coin
# vibration motors over nylon tufts, an ESP32-C3 board for Wi-Fi control.
name: coin-cell
model: quasi-static
robot:
  layout: differential
  mass: 15 g
  track_width: {min: 33 mm, max: 35 mm}
  body: {length: 28 mm, width: 48 mm, height: 8.6 mm}
motor:
  unbalance: 2e-8 kg*m
  speed: {min: 3000 rpm, max: 14000 rpm}
  shape: coin
brush:
  material: nylon-6-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 60
  length: {min: 4 mm, max: 12 mm}
  inclination: {min: 20 deg, max: 75 deg}
target:
  velocity: 2 cm/s
components:
  motor: coin-10x3.4
  battery: cr2032
  board: esp32-c3-supermini
