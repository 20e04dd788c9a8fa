"""brushdesign: design, optimize, control and print vibration-driven brushbots.

The package follows the pipeline spec -> physics -> optimize -> control -> cad
-> report; ``brushdesign.cli`` is a thin layer over it.
"""

__version__ = "0.1.0"
