# TetraVolume::IO (vtk.module): readers, writers and TetGen meshing. TetGen (a library built
# with TETLIBRARY) is private: neither its headers nor its library reach the module's users.
tetravolume_add_module(TetraVolume::IO)
vtk_module_include(TetraVolume::IO PRIVATE "${TETGEN_INCLUDE_DIR}")
vtk_module_definitions(TetraVolume::IO PRIVATE TETLIBRARY)
vtk_module_link(TetraVolume::IO PRIVATE "${TETGEN_LIBRARY}")
