"""A second opinion from a physics engine: the design as a MuJoCo model, and runs of it.

:mod:`brushdesign.sim.mjcf` writes the model (plain XML, no ``mujoco`` import);
:mod:`brushdesign.sim.run` settles, runs and measures it with MuJoCo (timestep study,
contact time-constant sensitivity, validity map over motor speed);
:mod:`brushdesign.sim.compare` judges the fast model against the engine (no ``mujoco``
import, so the report can use it).
"""
