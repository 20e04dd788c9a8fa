"""A second opinion from a physics engine: the design as a MuJoCo model, and runs of it.

:mod:`brushdesign.sim.mjcf` writes the model (plain XML, no ``mujoco`` import);
:mod:`brushdesign.sim.run` settles, runs and measures it with MuJoCo.
"""
