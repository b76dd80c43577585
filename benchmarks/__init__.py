"""hertzshock's measurement tools: benchmarks, hard-case matrices, doc and data generators.

Outside the three library packages (``lattice``, ``continuum``, ``compare``) and not in the
installed wheel: they run from a source checkout, through ``hertzshock bench NAME``.
"""
