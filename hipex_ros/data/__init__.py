"""Data files installed with hipex_ros (the bundled vehicle and test meshes in ``meshes/``)."""
