# A slow test sled on a bundle of stiff nylon bristles, as designed from datasheet
# numbers, before calibration: nylon-6 from the material library and the motor's stated
# unbalance.  runs.csv holds speeds measured on the table at several motor speeds and
# inclinations; `brushdesign calibrate sled-bot.yaml runs.csv` fits the model to them.
# The motor runs far below the first mode of the body on its bristles (the quasi-static
# range) and the weight bends the bristles by a fraction of a degree.
name: sled-bot
model: quasi-static
robot:
  layout: single
  mass: 40 g
  body: {length: 45 mm, width: 50 mm, height: 18 mm}
motor:
  unbalance: 4e-6 kg*m   # datasheet
  speed: {min: 500 rpm, max: 3000 rpm}
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.5 mm}
  bristles: 200
  length: 6 mm
  inclination: {min: 15 deg, max: 75 deg}
target:
  velocity: 0.1 mm/s
