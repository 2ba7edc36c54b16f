vtk_module_add_module(TetraVolume::Representation
  CLASSES vtkTetraVolumeRepresentation)
vtk_module_compile_options(TetraVolume::Representation PRIVATE -Wall -Wextra)
