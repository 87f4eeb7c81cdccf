"""The ParaView plugin's parts, imported by the plugin file ``../sphmoments_filters.py``:
``names`` (the library's names and defaults; plain Python), ``properties`` (the filters' panel;
needs ParaView) and ``vtk_data`` (particles from VTK point sets and the result as point arrays;
needs VTK). A directory of its own, so that ParaView, which loads every ``.py`` file of a
``PV_PLUGIN_PATH`` directory as a plugin, loads only the plugin file.
"""
