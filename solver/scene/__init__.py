"""The scene: from a config to what the core is built from (``build.build_scene``).

Owns the tank's particle layout (walls, paddle, flaps on the fluid lattice: ``tank``) and the
composition of the flume's sizing with the flaps (``build``). It sits above the flume and the
bodies and may import them, the core's layout types and constants, config and errors; the core,
the flume and the bodies never import it.
"""
