# A small differential-drive bristle bot as designed from datasheet numbers, before
# calibration: nylon-6 bristles from the material library, the pager motor's stated
# unbalance.  runs.csv holds speeds measured on the table at several motor speeds and
# inclinations; `brushdesign calibrate pager-bot.yaml runs.csv` fits the model to them.
name: pager-bot
model: quasi-static
robot:
  layout: differential
  mass: 60 g
  track_width: 40 mm
  body: {length: 45 mm, width: 50 mm, height: 18 mm}
  body_radius: 32 mm
motor:
  unbalance: 1e-7 kg*m   # datasheet
  speed: {min: 2000 rpm, max: 14000 rpm}
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 40
  length: 6 mm
  inclination: {min: 15 deg, max: 75 deg}
target:
  velocity: 3 cm/s
