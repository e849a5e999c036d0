"""The CAD-facing layer: curves of OCP, build123d and CadQuery in, results out in kind.

:mod:`~cadbertrand.cad.world` converts arguments and results, :mod:`~cadbertrand.cad.api`
holds the public functions, :mod:`~cadbertrand.cad.bd_objects` build123d's builder
objects and :mod:`~cadbertrand.cad.cq_plugin` CadQuery's ``Workplane`` methods. Kernels
are imported lazily: importing this package loads none.
"""
