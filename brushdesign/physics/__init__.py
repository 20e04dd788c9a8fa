"""Physics of the brushbot: regime I beam and lumped brush, regime II hopping,
which regime applies, and the brush-set layouts."""


def __getattr__(name: str):
    """``evaluate_batch`` and ``BatchPerformance``, imported on first use (numba is heavy)."""
    if name in ("evaluate_batch", "BatchPerformance"):
        from brushdesign.physics import batch

        return getattr(batch, name)
    raise AttributeError(f"module 'brushdesign.physics' has no attribute {name!r}")
