# Bundled brush materials: typical room-temperature values.
# damping_ratio is half the loss coefficient (zeta = eta / 2) for light damping.
# Sources are given per entry; values are typical, check your supplier's sheet.
steel:
  # Paper (Notomista et al. 2019) uses E = 2.1e11 N/m^2 for its steel rods.
  # Density and yield: EN 10025 S235 / ASTM A36 structural steel (yield >= 235-250 MPa).
  # Loss coefficient ~1e-3 (Ashby, Materials Selection in Mechanical Design, 4th ed., loss-coefficient chart),
  # raised to zeta = 0.005 for the losses of a clamped rod.
  youngs_modulus: 210 GPa
  density: 7850 kg/m^3
  yield_strength: 250 MPa
  damping_ratio: 0.005
spring-steel:
  # ASTM A228 music wire: E = 207 GPa, density 7850 kg/m^3 (ASTM A228 / SAE J178);
  # yield in bending taken as 0.75 of a 2 GPa tensile strength for ~1 mm wire.
  # Loss coefficient ~5e-4 (Ashby chart), clamped: zeta = 0.003.
  youngs_modulus: 207 GPa
  density: 7850 kg/m^3
  yield_strength: 1500 MPa
  damping_ratio: 0.003
nylon-6:
  # PA6 monofilament, conditioned: E ~ 2.5 GPa, density 1140 kg/m^3, yield ~ 70 MPa
  # (MatWeb "Overview of materials for Nylon 6, Unreinforced"); loss coefficient ~0.04 (Ashby chart).
  youngs_modulus: 2.5 GPa
  density: 1140 kg/m^3
  yield_strength: 70 MPa
  damping_ratio: 0.02
nylon-6-6:
  # PA66 monofilament (common toothbrush bristle), conditioned: E ~ 2.8 GPa, density 1140 kg/m^3,
  # yield ~ 80 MPa (MatWeb "Overview of materials for Nylon 66, Unreinforced"); loss coefficient ~0.04.
  youngs_modulus: 2.8 GPa
  density: 1140 kg/m^3
  yield_strength: 80 MPa
  damping_ratio: 0.02
pbt:
  # Polybutylene terephthalate bristle: E ~ 2.5 GPa, density 1310 kg/m^3, yield ~ 55 MPa
  # (MatWeb "Overview of materials for Polybutylene Terephthalate (PBT), Unreinforced"); loss coeff ~0.03.
  youngs_modulus: 2.5 GPa
  density: 1310 kg/m^3
  yield_strength: 55 MPa
  damping_ratio: 0.015
pla:
  # 3D-printing PLA: E ~ 3.5 GPa, density 1240 kg/m^3, yield ~ 60 MPa
  # (NatureWorks Ingeo 4043D technical data sheet); loss coefficient ~0.04.
  youngs_modulus: 3.5 GPa
  density: 1240 kg/m^3
  yield_strength: 60 MPa
  damping_ratio: 0.02
petg:
  # PETG: E ~ 2.1 GPa, density 1270 kg/m^3, yield ~ 50 MPa (Eastman Eastar 6763 data sheet);
  # loss coefficient ~0.04.
  youngs_modulus: 2.1 GPa
  density: 1270 kg/m^3
  yield_strength: 50 MPa
  damping_ratio: 0.02
