"""crankfe: crankshaft vibration in a running engine, by 3D beam finite elements.

Method: "Analysis of the Crankshaft Behavior on In-plane and Out-plane Mode at the
Firing Stage" (see README).  The numerical core lives in :mod:`crankfe.core`.
"""

__version__ = "0.1.0"
