"""Viscous CFD with OpenFOAM: mesh (gmsh), case files, solver runs, results (docs/cfd.md)."""
