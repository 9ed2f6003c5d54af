"""A 3D frame solver (6 DOF per node: ux, uy, uz, rx, ry, rz), on the plane solver's path.

Exact tapered space beams (force method: axial, torsion, bending in both planes, shear where the
section has shear areas), local axes from ``vecxz`` (the OpenSees convention), springs along a
direction, rotational springs about an axis, 6x6 bushings, supports and exact constraints
(rigid link, spherical, revolute, universal, prismatic, cylindrical, general MPC) by master-slave
elimination, the plane solver's verdicts; end releases; member loads and self-weight; stresses;
consistent and lumped mass and modes; geometric stiffness, buckling and the second-order solve;
VTK.  Modules: :mod:`.sections`, :mod:`.element`, :mod:`.constraints`, :mod:`.releases`,
:mod:`.assembly`, :mod:`.loads`, :mod:`.mass`, :mod:`.model`, :mod:`.solution`, :mod:`.modal`,
:mod:`.geometric`, :mod:`.buckling`, :mod:`.vtk`.
"""
from .model import SpaceFrameModel
from .sections import SpaceSection
from .solution import SpaceSolution, solve

__all__ = ["SpaceFrameModel", "SpaceSection", "SpaceSolution", "solve"]
