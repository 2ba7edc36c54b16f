# TetraVolume::Core (vtk.module): GL-free; no OpenGL module among its dependencies.
tetravolume_add_module(TetraVolume::Core)
