# TetraVolume::OpenGL (vtk.module): the mappers and their shaders, over TetraVolume::Core.
tetravolume_add_module(TetraVolume::OpenGL)
