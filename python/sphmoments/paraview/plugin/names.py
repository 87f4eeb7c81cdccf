"""The ParaView filters' names and defaults: the library's, from the package (so they cannot
drift from the command line's), and the panel's two special choices. Plain Python: no ParaView
or VTK import.
"""

import inspect

import sphmoments

# kernels, surface methods and the criterion's thresholds (positions and volumes are chosen by
# the package too: vtk_data.particles)
KERNELS = tuple(sphmoments.KERNELS)
SURFACE_METHODS = tuple(sphmoments.SURFACE_METHODS)
CLASSIFY_DEFAULTS = dict(sphmoments.CLASSIFY_DEFAULTS)
# the panel's first choices: the package's defaults
DEFAULT_KERNEL = KERNELS.index(inspect.signature(sphmoments.moments).parameters["kernel"].default)
DEFAULT_SURFACE_METHOD = SURFACE_METHODS.index(
    inspect.signature(sphmoments.classify).parameters["surface_method"].default
)

# the array choices "recognised names" (volume, mass, density) and "no array"
AUTO = "(auto)"
NONE = "None"
