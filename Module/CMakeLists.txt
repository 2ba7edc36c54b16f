paraview_add_plugin(TetraVolumePlugin
  REQUIRED_ON_CLIENT
  REQUIRED_ON_SERVER
  VERSION "${PROJECT_VERSION}"
  MODULES TetraVolume::Representation
  MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Representation/vtk.module"
  SERVER_MANAGER_XML "${CMAKE_CURRENT_SOURCE_DIR}/TetraVolumeRepresentation.xml"
  XML_DOCUMENTATION OFF)
