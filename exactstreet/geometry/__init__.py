"""Exact planar geometry: the kernel's predicates, polygons and their float filters,
ray shooting, triangulation, visibility, critical lines and shortest paths."""
