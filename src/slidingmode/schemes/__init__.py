"""Control schemes: sliding variables and actuator maps around each plant (base.Scheme).

Every module here is imported on package import, so its blocks register themselves.
"""

from slidingmode.registry import import_submodules

import_submodules(__name__)
