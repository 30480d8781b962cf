"""motorsel: pick the electric motor and gear ratio for an inertial positioning move.

The physics is J. H. Meier and J. W. Raider, "Electric Motor Requirements for Positioning an Inertial
Load", IBM J. Res. Develop. 20(2), 1976.  The pure, vectorised theory lives in :mod:`motorsel.core`.
"""

__version__ = "0.1.0"
