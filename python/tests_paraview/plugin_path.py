"""The plugin loaded the PV_PLUGIN_PATH way: ParaView loads every .py file of the directory
(sphmoments/paraview) at start; both filters must be there. ci.sh runs it with pvpython and
fails on any traceback in the output (a helper module loaded as a plugin would give one).

    PV_PLUGIN_PATH=.../sphmoments/paraview pvpython plugin_path.py
"""

import sys

import paraview.simple as simple

missing = [f for f in ("SPHMoments", "SPHClassify") if not hasattr(simple, f)]
if missing:
    print("PV_PLUGIN_PATH: filters missing: %s" % ", ".join(missing))
    sys.exit(1)
print("PV_PLUGIN_PATH: SPHMoments and SPHClassify loaded")
