"""One module per file brushdesign writes and reads back: its format number, a
writer that takes plain data, and a strict reader that returns a frozen dataclass.

The package stands below the optimizer, the controllers, the CAD and the
report: it imports the spec, the physics results and :mod:`brushdesign.io`
only, and each producer hands it plain data (dataclasses read by attribute,
numbers, arrays).

- :mod:`brushdesign.formats.tracking`: ``tracking.json`` of ``brushdesign track``.
"""
