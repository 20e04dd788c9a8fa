"""Physics of the brushbot: regime I beam and lumped brush, regime II hopping,
which regime applies, and the brush-set layouts."""
